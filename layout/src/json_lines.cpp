#include "json_lines.hpp"

#include <algorithm>
#include <unordered_set>

namespace vantage::layout::detail {

std::string Member(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string Element(const std::string& parent, size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::optional<size_t> FirstTooDeep(const std::string& text, int max_depth) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::nullopt;
}

int LineOfByte(const std::string& text, size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + byte, '\n'));
}

JsonLineIndex::JsonLineIndex(const std::string& text) : text_(text) {
  SkipSpace();
  if (pos_ < text_.size()) Value("");
}

int JsonLineIndex::LineOf(const std::string& path) const {
  std::string p = path;
  while (true) {
    if (auto it = lines_.find(p); it != lines_.end()) return it->second;
    if (p.empty()) return 0;
    // Strip the last ".key" or "[i]".
    const size_t cut = p.find_last_of(".[");
    p = cut == std::string::npos ? std::string() : p.substr(0, cut);
  }
}

void JsonLineIndex::SkipSpace() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == '\n') {
      ++line_;
    } else if (c != ' ' && c != '\t' && c != '\r') {
      break;
    }
    ++pos_;
  }
}

std::string JsonLineIndex::String() {
  // At the opening quote. Escapes are kept raw: keys are compared, not decoded
  // (the layout format's keys are plain ASCII).
  std::string out;
  ++pos_;
  while (pos_ < text_.size() && text_[pos_] != '"') {
    if (text_[pos_] == '\\' && pos_ + 1 < text_.size()) out.push_back(text_[pos_++]);
    out.push_back(text_[pos_++]);
  }
  ++pos_;  // closing quote
  return out;
}

void JsonLineIndex::Value(const std::string& path) {
  lines_.emplace(path, line_);
  const char c = text_[pos_];
  if (c == '{') {
    Object(path);
  } else if (c == '[') {
    Array(path);
  } else if (c == '"') {
    String();
  } else {  // number, true, false, null
    while (pos_ < text_.size() &&
           std::string_view(",]} \t\r\n").find(text_[pos_]) == std::string_view::npos)
      ++pos_;
  }
}

void JsonLineIndex::Object(const std::string& path) {
  ++pos_;  // '{'
  std::unordered_set<std::string> seen;
  SkipSpace();
  while (pos_ < text_.size() && text_[pos_] != '}') {
    const int key_line = line_;
    const std::string key = String();
    const std::string child = Member(path, key);
    if (!seen.insert(key).second && !duplicate_) duplicate_ = {child, key_line};
    lines_[child] = key_line;  // a duplicate key points at its last occurrence
    SkipSpace();
    ++pos_;  // ':'
    SkipSpace();
    Value(child);  // keeps the key's line (emplace does not overwrite)
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == ',') ++pos_;
    SkipSpace();
  }
  ++pos_;  // '}'
}

void JsonLineIndex::Array(const std::string& path) {
  ++pos_;  // '['
  SkipSpace();
  size_t index = 0;
  while (pos_ < text_.size() && text_[pos_] != ']') {
    Value(Element(path, index++));
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == ',') ++pos_;
    SkipSpace();
  }
  ++pos_;  // ']'
}

}  // namespace vantage::layout::detail

#pragma once
// Line numbers for JSON values. nlohmann::json keeps no positions, so this scans
// text that nlohmann already accepted and records where every value starts.
// Paths are written as in messages: "" for the root, "cameras[2].yaw_deg".

#include <optional>
#include <string>
#include <unordered_map>

namespace vantage::layout::detail {

class JsonLineIndex {
 public:
  // Precondition: `text` is valid JSON (nlohmann::json::parse succeeded).
  explicit JsonLineIndex(const std::string& text);

  // 1-based line of the value at `path` (for object members: the key's line);
  // falls back to the nearest recorded parent, 0 when nothing is known.
  int LineOf(const std::string& path) const;

  struct DuplicateKey {
    std::string path;  // of the second occurrence
    int line = 0;
  };
  // The first key that occurs twice in one object (nlohmann keeps the last one
  // silently, so the loader reports it).
  const std::optional<DuplicateKey>& first_duplicate() const { return duplicate_; }

 private:
  void Value(const std::string& path);
  void Object(const std::string& path);
  void Array(const std::string& path);
  std::string String();
  void SkipSpace();

  const std::string& text_;
  size_t pos_ = 0;
  int line_ = 1;
  std::unordered_map<std::string, int> lines_;
  std::optional<DuplicateKey> duplicate_;
};

// Byte offset of the first '[' or '{' (outside strings) nested deeper than
// `max_depth`; nullopt when none is. Linear, no allocation: run it before
// parsing, whose cost (and JsonLineIndex's paths) grow with the depth.
std::optional<size_t> FirstTooDeep(const std::string& text, int max_depth);

// 1-based line of byte offset `byte` (0-based) in `text`.
int LineOfByte(const std::string& text, size_t byte);

// "a.b" / "a[3]" path helpers.
std::string Member(const std::string& parent, const std::string& key);
std::string Element(const std::string& parent, size_t index);

}  // namespace vantage::layout::detail

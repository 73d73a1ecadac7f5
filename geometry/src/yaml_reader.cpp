#include "vantage/geometry/detail/yaml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string_view>

#include "vantage/errors.hpp"
#include "vantage/limits.hpp"

namespace vantage::geometry::detail {
namespace {

// 1-based line of `mark`, or `fallback` when it has none.
int LineOf(const YAML::Mark& mark, int fallback) {
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

std::string JoinNames(std::initializer_list<const char*> names) {
  std::string list;
  for (const char* n : names) list += (list.empty() ? "" : ", ") + std::string(n);
  return list;
}

std::string UnknownKey(const std::string& name,
                       std::initializer_list<const char*> allowed, bool suggest) {
  if (!suggest) return "unknown key (expected one of: " + JoinNames(allowed) + ")";
  const char* best = ClosestKey(name, allowed);
  const std::string hint = best ? "did you mean " + Quoted(best) + "?"
                                : "expected one of: " + JoinNames(allowed);
  return "unknown key (got " + Quoted(name) + ", " + hint + ")";
}

}  // namespace

std::string Quoted(const std::string& s) {
  constexpr size_t kMax = 40;
  return "\"" + (s.size() > kMax ? s.substr(0, kMax) + "..." : s) + "\"";
}

// Text, not a number or a flag: quoted ("57", tag "!") or tagged `!!str 57`.
bool IsQuoted(const YAML::Node& n) {
  return n.IsScalar() && (n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str");
}

std::string Describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      if (IsQuoted(n)) return Quoted(n.Scalar());
      return n.Scalar().size() > 40 ? n.Scalar().substr(0, 40) + "..." : n.Scalar();
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(n.size()) +
             (n.size() == 1 ? " item" : " items");
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "nothing";
  }
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

const char* ClosestKey(const std::string& name,
                       std::initializer_list<const char*> allowed) {
  const char* best = nullptr;
  size_t best_d = 0;
  for (const char* a : allowed) {
    const size_t d = EditDistance(name, a);
    const size_t close = std::max<size_t>(1, std::max(name.size(), std::strlen(a)) / 3);
    if (d <= close && (!best || d < best_d)) best_d = d, best = a;
  }
  return best;
}

namespace {

// The lines of `text` (without their '\n') with their 1-based numbers: calls
// `f(number, line)` until it returns a non-zero line number, which is returned
// (0 when it never does).
template <typename F>
int FindLine(const std::string& text, F&& f) {
  int number = 1;
  for (size_t pos = 0; pos < text.size(); ++number) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    if (const int found = f(number, std::string_view(text.data() + pos, end - pos)))
      return found;
    pos = end + 1;
  }
  return 0;
}

// The line of a document marker (`---` at column 0) that follows content, 0 when
// none does. Lexical: YAML::LoadAll loops forever on some later documents
// (fuzz/scene_fuzz.cpp found "v 1\n---\n,ersio"), and a marker at column 0 ends
// any scalar, so it always starts a document.
int SecondDocumentLine(const std::string& text) {
  bool content = false;
  return FindLine(text, [&](int line, std::string_view l) {
    std::string_view rest = l;
    if (l.substr(0, 3) == "---" &&
        (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r')) {
      if (content) return line;
      rest = l.substr(3);
    }
    const size_t first = rest.find_first_not_of(" \t\r");
    if (first != std::string_view::npos && rest[first] != '#' && rest[first] != '%' &&
        rest.substr(first, 3) != "...")
      content = true;
    return 0;
  });
}

// The 1-based line of the first tab in a line's indentation, at or before
// `up_to` (any line when 0); 0 when there is none. YAML forbids tabs there and
// yaml-cpp then reports a puzzling "illegal map value" or the like.
int TabIndentLine(const std::string& text, int up_to) {
  const int found = FindLine(text, [&](int line, std::string_view l) {
    if (up_to > 0 && line > up_to) return -1;  // stop: none up to `up_to`
    const size_t first = l.find_first_not_of(' ');
    return first < l.size() && l[first] == '\t' ? line : 0;
  });
  return std::max(found, 0);
}

// A line of a block map (`key:` or `key: value` after the indentation), as a
// quoted text running past its own line swallows.
bool LooksLikeKeyLine(std::string_view l) {
  const size_t first = l.find_first_not_of(" \t");
  if (first == std::string_view::npos) return false;
  size_t i = first;
  if (l.substr(i, 2) == "- ") i = l.find_first_not_of(' ', i + 1);
  const size_t start = i;
  while (i < l.size() && (std::isalnum(static_cast<unsigned char>(l[i])) || l[i] == '_' ||
                          l[i] == '-' || l[i] == '.'))
    ++i;
  return i > start && i < l.size() && l[i] == ':' &&
         (i + 1 == l.size() || l[i + 1] == ' ' || l[i + 1] == '\r');
}

// Where a quoted scalar is left open: the line of its opening quote, when the
// quote is never closed or its text runs over a later line that looks like a
// `key:` (a forgotten closing quote: YAML reads on, and the keys it swallowed
// would be reported missing further down). 0 when none is. Lexical, like
// SecondDocumentLine: a quote opens a scalar only where a value starts (line
// start, after `: `, `- `, `[`, `{`, `,` or `? `); `#` after a space starts a
// comment; `\"` and `''` escape inside double and single quotes.
int UnclosedQuoteLine(const std::string& text) {
  char open = 0;  // the quote being read, 0 outside quotes
  int open_line = 0;
  bool swallowed_key = false;
  const int closed_late = FindLine(text, [&](int line, std::string_view l) {
    size_t i = 0;
    if (open) {
      if (LooksLikeKeyLine(l)) swallowed_key = true;
    } else {
      i = l.find_first_not_of(" \t");
    }
    char prev = 0;  // the last non-blank character outside quotes on this line
    for (; i < l.size(); ++i) {
      const char c = l[i];
      if (open == '"') {
        if (c == '\\')
          ++i;
        else if (c == '"')
          open = 0, prev = '"';
        if (!open && swallowed_key) return open_line;
        continue;
      }
      if (open == '\'') {
        if (c == '\'' && i + 1 < l.size() && l[i + 1] == '\'')
          ++i;
        else if (c == '\'')
          open = 0, prev = '\'';
        if (!open && swallowed_key) return open_line;
        continue;
      }
      if (c == '#' && (i == 0 || l[i - 1] == ' ' || l[i - 1] == '\t')) break;
      if ((c == '"' || c == '\'') &&
          (prev == 0 || prev == ':' || prev == '-' || prev == '[' || prev == '{' ||
           prev == ',' || prev == '?')) {
        open = c, open_line = line, swallowed_key = false;
        continue;
      }
      if (c != ' ' && c != '\t' && c != '\r') prev = c;
    }
    return 0;
  });
  return closed_late ? closed_late : open ? open_line : 0;
}

}  // namespace

YAML::Node LoadYaml(const std::string& text, const std::string& file,
                    const std::string& syntax_prefix, const std::string& other_prefix) {
  // yaml-cpp 0.7 can loop forever on a NUL byte (found by fuzz/scene_fuzz.cpp).
  if (const size_t nul = text.find('\0'); nul != std::string::npos)
    throw InputError(
        file, 1 + static_cast<int>(std::count(text.begin(), text.begin() + nul, '\n')),
        "", "contains a NUL byte: not a text file");
  if (const int second = SecondDocumentLine(text); second > 0)
    throw InputError(file, second, "",
                     "a second YAML document (after ---): a file holds one document");
  if (const int quote = UnclosedQuoteLine(text); quote > 0)
    throw InputError(file, quote, "",
                     syntax_prefix +
                         "unclosed quote: the quoted text starting on this line runs "
                         "on over the next keys (close it on its line)");
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    const int line = LineOf(e.mark, 0);
    if (const int tab = TabIndentLine(text, line); tab > 0)
      throw InputError(file, tab, "",
                       syntax_prefix + "tabs are not allowed in YAML (line " +
                           std::to_string(tab) + "): indent with spaces");
    throw InputError(file, line, "", syntax_prefix + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(file, LineOf(e.mark, 0), "", other_prefix + e.msg);
  }
}

// --- Value -------------------------------------------------------------------

Value::Value(const Source* source, YAML::Node node, std::string path, int line,
             bool prefer_line)
    : source_(source), node_(std::move(node)), path_(std::move(path)) {
  line_ = prefer_line || node_.IsNull() ? line : LineOf(node_.Mark(), line);
}

void Value::Fail(const std::string& problem) const {
  throw InputError(source_->file, line_, path_, problem);
}

void Value::FailGot(const std::string& problem) const {
  Fail(problem + " (got " + Describe(node_) + ")");
}

double Value::Number() const {
  if (!node_.IsScalar() || IsQuoted(node_)) FailGot("expected a number");
  double v = 0.0;
  if (!YAML::convert<double>::decode(node_, v)) FailGot("expected a number");
  if (!std::isfinite(v)) FailGot("must be a finite number");
  return v;
}

double Value::NumberAtLeast(double lo) const {
  const double v = Number();
  if (v < lo) FailGot("must be >= " + Num(lo));
  return v;
}

double Value::Positive() const {
  const double v = Number();
  if (!(v > 0.0)) FailGot("must be > 0");
  return v;
}

double Value::NumberIn(double lo, double hi, bool hi_inclusive, const char* unit) const {
  const double v = Number();
  if (!(v > lo && (hi_inclusive ? v <= hi : v < hi)))
    FailGot("must be in (" + Num(lo) + ", " + Num(hi) + (hi_inclusive ? "]" : ")") +
            unit);
  return v;
}

long long Value::Integer() const {
  if (!node_.IsScalar() || IsQuoted(node_)) FailGot("expected an integer");
  long long v = 0;
  if (!YAML::convert<long long>::decode(node_, v)) FailGot("expected an integer");
  return v;
}

bool Value::Bool() const {
  if (!node_.IsScalar() || IsQuoted(node_)) FailGot("expected true or false");
  bool v = false;
  if (!YAML::convert<bool>::decode(node_, v)) FailGot("expected true or false");
  return v;
}

std::string Value::String() const {
  if (!node_.IsScalar()) FailGot("expected a text value");
  if (node_.Scalar().empty()) FailGot("must not be empty");
  return node_.Scalar();
}

std::string Value::OneOf(std::initializer_list<const char*> choices) const {
  const std::string s = String();
  for (const char* c : choices)
    if (s == c) return s;
  FailGot("expected one of: " + JoinNames(choices));
}

std::vector<Value> Value::List(size_t min_items) const {
  if (!node_.IsSequence()) FailGot("expected a list");
  if (node_.size() < min_items)
    FailGot("expected at least " + std::to_string(min_items) +
            (min_items == 1 ? " item" : " items"));
  std::vector<Value> items;
  const YAML::Node& seq = node_;  // const: operator[] must not insert
  for (size_t i = 0; i < seq.size(); ++i)
    items.emplace_back(source_, seq[i], path_ + "[" + std::to_string(i) + "]", line_);
  return items;
}

std::vector<double> Value::Numbers(size_t n) const {
  if (!node_.IsSequence() || node_.size() != n)
    FailGot("expected a list of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const Value& item : List()) out.push_back(item.Number());
  return out;
}

// Positions, sizes and ranges of a scene lie within +-kMaxCoordinateM
// (vantage/limits.hpp): larger ones are typos, and sizes derived from them
// (rail length, grid points) would not fit in memory.
void Value::CheckCoordinates(const std::vector<double>& v) const {
  for (double x : v)
    if (!(std::abs(x) <= kMaxCoordinateM)) {
      std::string got;
      for (double y : v) got.append(got.empty() ? "" : ", ").append(Num(y));
      Fail("must lie within +-" + Num(kMaxCoordinateM) + " m (got [" + got + "])");
    }
}

Eigen::Vector3d Value::Vec3() const {
  const auto v = Numbers(3);
  CheckCoordinates(v);
  return {v[0], v[1], v[2]};
}

Eigen::Vector2d Value::Vec2() const {
  const auto v = Numbers(2);
  CheckCoordinates(v);
  return {v[0], v[1]};
}

double Value::Coordinate() const {
  const double v = Number();
  CheckCoordinates({v});
  return v;
}

std::pair<double, double> Value::Range(bool strict) const {
  const auto v = Numbers(2);
  CheckCoordinates(v);
  if (strict ? !(v[0] < v[1]) : !(v[0] <= v[1]))
    Fail(std::string("the range is empty: the first value must be ") +
         (strict ? "<" : "<=") + " the second (got [" + Num(v[0]) + ", " + Num(v[1]) +
         "])");
  return {v[0], v[1]};
}

// --- Map ---------------------------------------------------------------------

Map::Map(const Value& self, std::initializer_list<const char*> allowed, MapStyle style)
    : self_(self) {
  if (!self.node().IsMap()) self.FailGot("expected a map of keys");
  const std::string& file = self.source()->file;
  std::vector<int> key_lines;  // of entries_, for duplicates
  for (auto it = self.node().begin(); it != self.node().end(); ++it) {
    // Copies: `it->first` lives in a temporary proxy.
    const YAML::Node key = it->first;
    const YAML::Node value = it->second;
    const int key_line = LineOf(key.Mark(), self.line());
    if (!key.IsScalar())
      throw InputError(file, key_line, self.path(),
                       "keys must be plain names (got " + Describe(key) + ")");
    const std::string name = key.Scalar();
    const std::string path = Join(name);
    if (std::find_if(allowed.begin(), allowed.end(),
                     [&](const char* a) { return name == a; }) == allowed.end())
      throw InputError(file, key_line, path,
                       UnknownKey(name, allowed, style.suggest_key));
    for (size_t i = 0; i < entries_.size(); ++i)
      if (entries_[i].first == name)
        throw InputError(
            file, key_line, path,
            "duplicate key (first given on line " + std::to_string(key_lines[i]) + ")");
    key_lines.push_back(key_line);
    entries_.emplace_back(
        name, Value(self.source(), value, path, key_line, style.value_on_key_line));
  }
}

std::optional<Value> Map::Get(const char* key) const {
  const Value* v = Find(key);
  return v ? std::optional<Value>(*v) : std::nullopt;
}

Value Map::Need(const char* key) const {
  if (const Value* v = Find(key)) return *v;
  throw InputError(self_.source()->file, self_.line(), Join(key),
                   "required key is missing");
}

std::string Map::Join(const std::string& key) const {
  return self_.path().empty() ? key : self_.path() + "." + key;
}

const Value* Map::Find(const char* key) const {
  for (const auto& e : entries_)
    if (e.first == key) return &e.second;
  return nullptr;
}

}  // namespace vantage::geometry::detail

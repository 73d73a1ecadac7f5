#include "vantage/geometry/detail/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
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
  const char* best = nullptr;
  size_t best_d = 3;  // suggest only close matches
  for (const char* a : allowed) {
    const size_t d = EditDistance(name, a);
    if (d < best_d) best_d = d, best = a;
  }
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

namespace {

// The line of a document marker (`---` at column 0) that follows content, 0 when
// none does. Lexical: YAML::LoadAll loops forever on some later documents
// (fuzz/scene_fuzz.cpp found "v 1\n---\n,ersio"), and a marker at column 0 ends
// any scalar, so it always starts a document.
int SecondDocumentLine(const std::string& text) {
  bool content = false;
  int line = 1;
  for (size_t pos = 0; pos < text.size(); ++line) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view l(text.data() + pos, end - pos);
    pos = end + 1;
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
  }
  return 0;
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
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file, LineOf(e.mark, 0), "", syntax_prefix + e.msg);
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

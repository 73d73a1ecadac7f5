#pragma once
// Detail API, shared by the project's YAML readers (scene files in geometry/,
// as-built files in layout/); not for users, it changes with those readers.
//
// Typed access to a YAML document that reports every problem once, as
// InputError(file, line, field.path, problem): `file:line: field.path: what is
// wrong (got X)`. Lines are 1-based. Exposes YAML::Node, so yaml-cpp is a
// PUBLIC dependency of vantage::geometry.
//
// Values hold yaml-cpp nodes, which are not safe to read from several threads
// at once: use a document from one thread at a time.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/geometry/format.hpp"

namespace vantage::geometry::detail {

// The file a document was read from.
struct Source {
  std::string file;      // names the file in messages
  std::string base_dir;  // relative paths given in the file resolve here ("": unused)
};

// Numbers in messages: geometry::Num (format.hpp).
using geometry::Num;

// `s` in double quotes, cut to 40 characters and "..." when longer.
std::string Quoted(const std::string& s);

// A scalar written in quotes ("60"): text, never a number or a boolean.
bool IsQuoted(const YAML::Node& n);

// How a node looks, for "(got X)": the scalar (quoted when it was, cut to 40
// characters), "a list of N items", "a map" or "nothing".
std::string Describe(const YAML::Node& n);

// Levenshtein distance (insertions, deletions, substitutions).
size_t EditDistance(const std::string& a, const std::string& b);

// The allowed key closest to `name` when it is close enough to suggest (at most
// max(1, longer length / 3) edits: "colr" -> "color", but "z" is not "id"), else
// nullptr. The first of equally close keys wins.
const char* ClosestKey(const std::string& name,
                       std::initializer_list<const char*> allowed);

// The document in `text`. Throws InputError(file, line or 0, "", prefix + yaml-cpp's
// message): `syntax_prefix` for parser errors, `other_prefix` for any other.
YAML::Node LoadYaml(const std::string& text, const std::string& file,
                    const std::string& syntax_prefix, const std::string& other_prefix);

// A node with its field path ("camera.hfov_deg", "rails[0]") and the line to
// report. The accessors check the type and throw InputError with "(got X)".
class Value {
 public:
  // `source` must outlive the value and everything made from it. `line` is used
  // when the node has no position of its own (null values are marked on the next
  // token's line) or when `prefer_line`.
  Value(const Source* source, YAML::Node node, std::string path, int line,
        bool prefer_line = false);

  const std::string& path() const { return path_; }
  int line() const { return line_; }
  const YAML::Node& node() const { return node_; }
  const Source* source() const { return source_; }

  [[noreturn]] void Fail(const std::string& problem) const;
  // Appends " (got <this value>)".
  [[noreturn]] void FailGot(const std::string& problem) const;

  // A finite number (not quoted).
  double Number() const;
  double NumberAtLeast(double lo) const;
  double Positive() const;
  // lo < v < hi, or lo < v <= hi when `hi_inclusive`; `unit` ends the message
  // (e.g. " deg").
  double NumberIn(double lo, double hi, bool hi_inclusive, const char* unit) const;
  long long Integer() const;
  bool Bool() const;
  // A non-empty scalar.
  std::string String() const;
  // A String() equal to one of `choices`.
  std::string OneOf(std::initializer_list<const char*> choices) const;

  // A list of at least `min_items`; item i has path `path[i]`.
  std::vector<Value> List(size_t min_items = 0) const;
  // A list of exactly n numbers.
  std::vector<double> Numbers(size_t n) const;
  // Vec3, Vec2, Coordinate and Range are positions or sizes: every number
  // within +-kMaxCoordinateM (vantage/limits.hpp), else Fail.
  Eigen::Vector3d Vec3() const;
  Eigen::Vector2d Vec2() const;
  double Coordinate() const;
  // [lo, hi] with lo <= hi (lo < hi when `strict`).
  std::pair<double, double> Range(bool strict) const;
  // Fails unless every |x| <= kMaxCoordinateM.
  void CheckCoordinates(const std::vector<double>& v) const;

 private:
  const Source* source_;
  YAML::Node node_;
  std::string path_;
  int line_ = 0;
};

// How a Map words an unknown key and where its values are reported. The
// defaults are the scene file's (docs/scene-format.md).
struct MapStyle {
  // true: `unknown key (got "colr", did you mean "color"?)`, or `(got "x",
  // expected one of: a, b)` when no allowed key is close; false: `unknown key
  // (expected one of: a, b)`.
  bool suggest_key = true;
  // true: a value is reported on its key's line (`camera:` rather than its first
  // entry); false: on its own line, its key's when it has none (null).
  bool value_on_key_line = true;
};

// A map whose keys are checked against `allowed` on construction: unknown,
// duplicate and non-scalar keys are errors.
class Map {
 public:
  Map(const Value& self, std::initializer_list<const char*> allowed, MapStyle style = {});

  const Value& self() const { return self_; }
  bool Has(const char* key) const { return Find(key) != nullptr; }
  std::optional<Value> Get(const char* key) const;
  // Throws `path.key: required key is missing` on the map's line.
  Value Need(const char* key) const;
  // Keys and values in file order.
  const std::vector<std::pair<std::string, Value>>& entries() const { return entries_; }

 private:
  std::string Join(const std::string& key) const;
  const Value* Find(const char* key) const;

  Value self_;
  std::vector<std::pair<std::string, Value>> entries_;
};

}  // namespace vantage::geometry::detail

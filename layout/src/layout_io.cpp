#include "vantage/layout/layout_io.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "json_lines.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/detail/yaml_reader.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/atomic_file.hpp"
#include "vantage/limits.hpp"

namespace vantage::layout {
namespace {

using geometry::DegToRad;
using geometry::RadToDeg;
using nlohmann::json;
using vantage::InputError;

constexpr const char* kFormatName = "vantage-layout";
constexpr int kOldestVersion = 1;

// A short rendering of a JSON value for "(got X)".
std::string Got(const json& v) {
  std::string text = v.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  std::string type = v.is_number() ? "number" : v.type_name();
  const bool vowel = type == "object" || type == "array";
  return text + ", " + (vowel ? "an " : "a ") + type;
}

std::string Num(double v) { return geometry::Num(v, 10); }

std::string FormatVector(const Eigen::Vector3d& v) {
  return "[" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]";
}

// Reads typed values out of a parsed document, throwing InputError with the
// value's JSON path and line.
class Reader {
 public:
  Reader(const std::string& file, const detail::JsonLineIndex& lines)
      : file_(file), lines_(lines) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& problem) const {
    throw InputError(file_, lines_.LineOf(path), path, problem);
  }

  void RequireObject(const json& v, const std::string& path) const {
    if (!v.is_object()) Fail(path, "expected an object (got " + Got(v) + ")");
  }

  void AllowedKeys(const json& obj, const std::string& path,
                   std::initializer_list<const char*> allowed) const {
    for (const auto& [key, value] : obj.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      const char* closest = geometry::detail::ClosestKey(key, allowed);
      Fail(detail::Member(path, key),
           "unknown key (" +
               (closest ? "did you mean " + std::string(closest) + "? " : "") +
               "expected one of: " + list + ")");
    }
  }

  const json& Required(const json& obj, const std::string& path, const char* key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) Fail(detail::Member(path, key), "missing required field");
    return *it;
  }

  const json* Optional(const json& obj, const char* key) const {
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }

  double Number(const json& v, const std::string& path) const {
    if (!v.is_number()) Fail(path, "expected a number (got " + Got(v) + ")");
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(path, "not a finite number (got " + Got(v) + ")");
    return d;
  }

  int64_t Integer(const json& v, const std::string& path, int64_t min) const {
    if (!v.is_number_integer()) Fail(path, "expected an integer (got " + Got(v) + ")");
    if (v.is_number_unsigned() &&
        v.get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
      Fail(path, "integer too large (got " + Got(v) + ")");
    const int64_t i = v.get<int64_t>();
    if (i < min)
      Fail(path, "must be >= " + std::to_string(min) + " (got " + Got(v) + ")");
    return i;
  }

  std::string String(const json& v, const std::string& path) const {
    if (!v.is_string()) Fail(path, "expected a string (got " + Got(v) + ")");
    return v.get<std::string>();
  }

  Eigen::Vector3d Vector3(const json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3)
      Fail(path, "expected [x, y, z] in metres (got " + Got(v) + ")");
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) out[i] = Number(v[i], detail::Element(path, i));
    return out;
  }

 private:
  const std::string& file_;
  const detail::JsonLineIndex& lines_;
};

using FailFn = std::function<void(const std::string& path, const std::string& problem)>;

std::string CameraPath(size_t i) { return detail::Element("cameras", i); }

// False (after `fail`) when the camera's pose is not `expected` (the pose its
// `mount` state gives: "rail" or "surface") within the tolerances.
bool PoseMatches(const PlacedCamera& camera, const geometry::Pose& expected,
                 const geometry::YawPitchRoll& want, const std::string& path,
                 const char* mount, const FailFn& fail) {
  const double offset = (camera.position - expected.translation()).norm();
  if (offset > kRailPositionTolerance_m) {
    fail(path + ".position",
         std::string("does not match the ") + mount + " state: " + Num(offset * 1e3) +
             " mm away (got " + FormatVector(camera.position) + ", " + mount +
             " state gives " + FormatVector(expected.translation()) + ")");
    return false;
  }
  const Eigen::AngleAxisd diff(expected.linear().transpose() *
                               geometry::RotationFromYpr(camera.orientation));
  if (std::abs(diff.angle()) > kRailAngleTolerance_rad) {
    fail(path + ".yaw_deg", std::string("orientation does not match the ") + mount +
                                " state: " + Num(RadToDeg(std::abs(diff.angle()))) +
                                " deg apart (got yaw " +
                                Num(RadToDeg(camera.orientation.yaw)) + ", pitch " +
                                Num(RadToDeg(camera.orientation.pitch)) + ", roll " +
                                Num(RadToDeg(camera.orientation.roll)) + "; " + mount +
                                " state gives yaw " + Num(RadToDeg(want.yaw)) +
                                ", pitch " + Num(RadToDeg(want.pitch)) + ", roll 0)");
    return false;
  }
  return true;
}

// False (after `fail`) when a surface camera is not on its surface.
bool CheckSurfaceCamera(const PlacedCamera& camera, const geometry::Scene& scene,
                        const std::string& path, const FailFn& fail) {
  const SurfacePlacement& placement = *camera.surface;
  const geometry::Surface* surface = scene.FindSurface(placement.surface_id);
  if (surface == nullptr) {
    std::string ids;
    for (const auto& f : scene.surfaces) ids += (ids.empty() ? "" : ", ") + f.id();
    fail(path + ".surface.id",
         "no such surface in the scene (got \"" + placement.surface_id +
             "\", scene has: " + (ids.empty() ? "no surfaces" : ids) + ")");
    return false;
  }
  const geometry::SurfaceState& state = placement.state;
  if (!surface->Contains(state.u, state.v, kRailPositionTolerance_m)) {
    fail(path + ".surface.u", "outside the surface's polygon (got u " + Num(state.u) +
                                  ", v " + Num(state.v) + ")");
    return false;
  }
  return PoseMatches(camera, surface->WorldTCamera(state), surface->Orientation(state),
                     path, "surface", fail);
}

// The scene checks shared by FromJson (with lines) and ValidateAgainstScene.
void CheckAgainstScene(const Layout& layout, const geometry::Scene& scene,
                       const FailFn& fail) {
  for (size_t i = 0; i < layout.cameras.size(); ++i) {
    const PlacedCamera& camera = layout.cameras[i];
    const std::string path = CameraPath(i);
    if (camera.surface && !CheckSurfaceCamera(camera, scene, path, fail)) return;
    if (!camera.rail) continue;
    const geometry::Rail* rail = scene.FindRail(camera.rail->rail_id);
    if (rail == nullptr) {
      std::string ids;
      for (const auto& r : scene.rails) ids += (ids.empty() ? "" : ", ") + r.id();
      fail(path + ".rail.id", "no such rail in the scene (got \"" + camera.rail->rail_id +
                                  "\", scene has: " + (ids.empty() ? "no rails" : ids) +
                                  ")");
      return;
    }
    const geometry::RailState& state = camera.rail->state;
    const double slack = kRailPositionTolerance_m;
    if (!rail->closed() && (state.s < -slack || state.s > rail->length() + slack)) {
      fail(path + ".rail.s", "beyond the rail's ends (got " + Num(state.s) +
                                 ", expected 0 to " + Num(rail->length()) + " m)");
      return;
    }
    if (!PoseMatches(camera, rail->WorldTCamera(state), rail->Orientation(state), path,
                     "rail", fail))
      return;
  }
}

PlacedCamera ReadCamera(const Reader& r, const json& v, const std::string& path) {
  r.RequireObject(v, path);
  r.AllowedKeys(
      v, path, {"id", "position", "yaw_deg", "pitch_deg", "roll_deg", "rail", "surface"});
  PlacedCamera camera;
  camera.id = r.String(r.Required(v, path, "id"), path + ".id");
  if (camera.id.empty()) r.Fail(path + ".id", "empty camera id");
  if (camera.id.size() > kMaxIdLength)
    r.Fail(path + ".id", "camera id longer than " + std::to_string(kMaxIdLength) +
                             " characters (got " + std::to_string(camera.id.size()) +
                             ")");
  camera.position = r.Vector3(r.Required(v, path, "position"), path + ".position");
  camera.orientation.yaw =
      DegToRad(r.Number(r.Required(v, path, "yaw_deg"), path + ".yaw_deg"));
  const double pitch_deg =
      r.Number(r.Required(v, path, "pitch_deg"), path + ".pitch_deg");
  if (std::abs(pitch_deg) > 90.0)
    r.Fail(path + ".pitch_deg",
           "must be within [-90, 90] degrees (got " + Num(pitch_deg) + ")");
  camera.orientation.pitch = DegToRad(pitch_deg);
  if (const json* roll = r.Optional(v, "roll_deg"))
    camera.orientation.roll = DegToRad(r.Number(*roll, path + ".roll_deg"));
  if (const json* rail = r.Optional(v, "rail")) {
    const std::string rp = path + ".rail";
    r.RequireObject(*rail, rp);
    r.AllowedKeys(*rail, rp, {"id", "s", "pitch_deg", "yaw_offset_deg"});
    RailPlacement placement;
    placement.rail_id = r.String(r.Required(*rail, rp, "id"), rp + ".id");
    if (placement.rail_id.empty()) r.Fail(rp + ".id", "empty rail id");
    placement.state.s = r.Number(r.Required(*rail, rp, "s"), rp + ".s");
    placement.state.pitch =
        DegToRad(r.Number(r.Required(*rail, rp, "pitch_deg"), rp + ".pitch_deg"));
    placement.state.yaw_offset = DegToRad(
        r.Number(r.Required(*rail, rp, "yaw_offset_deg"), rp + ".yaw_offset_deg"));
    camera.rail = placement;
  }
  if (const json* surface = r.Optional(v, "surface")) {
    const std::string sp = path + ".surface";
    if (camera.rail) r.Fail(sp, "a camera is on a rail or on a surface, not both");
    r.RequireObject(*surface, sp);
    r.AllowedKeys(*surface, sp, {"id", "u", "v", "pitch_deg", "yaw_offset_deg"});
    SurfacePlacement placement;
    placement.surface_id = r.String(r.Required(*surface, sp, "id"), sp + ".id");
    if (placement.surface_id.empty()) r.Fail(sp + ".id", "empty surface id");
    placement.state.u = r.Number(r.Required(*surface, sp, "u"), sp + ".u");
    placement.state.v = r.Number(r.Required(*surface, sp, "v"), sp + ".v");
    placement.state.pitch =
        DegToRad(r.Number(r.Required(*surface, sp, "pitch_deg"), sp + ".pitch_deg"));
    placement.state.yaw_offset = DegToRad(
        r.Number(r.Required(*surface, sp, "yaw_offset_deg"), sp + ".yaw_offset_deg"));
    camera.surface = placement;
  }
  return camera;
}

LayoutMetadata ReadMetadata(const Reader& r, const json& v, const std::string& path) {
  r.RequireObject(v, path);
  r.AllowedKeys(
      v, path,
      {"method", "seed", "lower_bound", "created_by", "created_at", "notes", "stats"});
  LayoutMetadata m;
  if (const json* x = r.Optional(v, "method")) m.method = r.String(*x, path + ".method");
  if (const json* x = r.Optional(v, "seed")) {
    if (!x->is_number_unsigned())
      r.Fail(path + ".seed", "expected an integer >= 0 (got " + Got(*x) + ")");
    m.seed = x->get<uint64_t>();
  }
  if (const json* x = r.Optional(v, "lower_bound")) {
    const int64_t lb = r.Integer(*x, path + ".lower_bound", 0);
    if (lb > std::numeric_limits<int>::max())
      r.Fail(path + ".lower_bound", "too large (got " + Got(*x) + ")");
    m.lower_bound = static_cast<int>(lb);
  }
  if (const json* x = r.Optional(v, "created_by"))
    m.created_by = r.String(*x, path + ".created_by");
  if (const json* x = r.Optional(v, "created_at"))
    m.created_at = r.String(*x, path + ".created_at");
  if (const json* x = r.Optional(v, "notes")) m.notes = r.String(*x, path + ".notes");
  if (const json* x = r.Optional(v, "stats")) {
    r.RequireObject(*x, path + ".stats");
    for (const auto& [key, value] : x->items())
      m.stats[key] = r.Number(value, path + ".stats." + key);
  }
  return m;
}

// The number that starts `text` at `pos`, or -1; `pos` moves past it.
long long DigitsAt(const std::string& text, size_t& pos) {
  const size_t end = text.find_first_not_of("0123456789", pos);
  if (end == pos || end == std::string::npos || end - pos > 12) return -1;
  const long long v = std::stoll(text.substr(pos, end - pos));
  pos = end;
  return v;
}

// nlohmann's parse errors read "[json.exception.parse_error.101] parse error at
// line 3, column 5: syntax error while parsing ..."; keep the line and the text.
// Found by hand, not by std::regex: its recursive matcher overflowed the stack on
// the long messages nlohmann gives for long runs of whitespace (fuzz/layout_fuzz).
[[noreturn]] void ThrowSyntaxError(const std::string& file, const std::string& text,
                                   const json::exception& e) {
  const std::string what = e.what();
  if (size_t at = what.find("at line "); at != std::string::npos) {
    size_t pos = at + 8;
    const long long line = DigitsAt(what, pos);
    if (line >= 0 && what.compare(pos, 9, ", column ") == 0) {
      pos += 9;
      const long long column = DigitsAt(what, pos);
      if (column >= 0 && what.compare(pos, 2, ": ") == 0)
        throw InputError(
            file, static_cast<int>(std::min<long long>(line, INT_MAX)), "JSON",
            what.substr(pos + 2) + " (column " + std::to_string(column) + ")");
    }
  }
  // Number overflow (out_of_range.406: "number overflow parsing '1e999'") has no
  // position: find the literal in the text.
  constexpr std::string_view kOverflow = "number overflow parsing '";
  if (const size_t at = what.find(kOverflow); at != std::string::npos) {
    const size_t begin = at + kOverflow.size();
    const std::string literal = what.substr(begin, what.find('\'', begin) - begin);
    const size_t in_text = text.find(literal);
    throw InputError(file,
                     in_text == std::string::npos ? 0 : detail::LineOfByte(text, in_text),
                     "JSON", "number out of range (got " + literal + ")");
  }
  const size_t close = what.find("] ");
  throw InputError(file, 0, "JSON",
                   close == std::string::npos ? what : what.substr(close + 2));
}

// Degrees for the file, rounded to 1e-9 deg (< 2e-11 rad): radians -> degrees
// rarely gives round numbers back (30 deg comes out as 29.999999999999996).
// Idempotent: a file read and written again is unchanged.
double FileDegrees(double rad) { return std::round(RadToDeg(rad) * 1e9) / 1e9; }

// nlohmann puts every array element on its own line; a position reads better as
// [x, y, z] on one line. Only arrays of plain numbers are joined.
std::string JoinNumberArrays(const std::string& text) {
  static const std::regex kArray(R"(\[\s+([-+0-9.eE]+(,\s+[-+0-9.eE]+)*)\s+\])");
  static const std::regex kSeparator(R"(,\s+)");
  std::string out;
  auto last = text.cbegin();
  for (std::sregex_iterator it(text.begin(), text.end(), kArray), end; it != end; ++it) {
    out.append(last, text.cbegin() + it->position(0));
    // Piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "[" + string.
    out.append("[")
        .append(std::regex_replace((*it)[1].str(), kSeparator, ", "))
        .append("]");
    last = text.cbegin() + it->position(0) + it->length(0);
  }
  out.append(last, text.cend());
  return out;
}

}  // namespace

Layout FromJson(const std::string& text, const std::string& name,
                const geometry::Scene* scene) {
  if (const std::optional<size_t> at = detail::FirstTooDeep(text, kMaxNestingDepth))
    throw InputError(name, detail::LineOfByte(text, *at), "nesting",
                     "arrays and objects nested deeper than the limit of " +
                         std::to_string(kMaxNestingDepth) + " levels");
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    ThrowSyntaxError(name, text, e);
  }
  const detail::JsonLineIndex lines(text);
  const Reader r(name, lines);
  if (const auto& dup = lines.first_duplicate())
    throw InputError(name, dup->line, dup->path, "duplicate key");
  if (!doc.is_object())
    r.Fail("", "expected a JSON object with \"version\" and \"cameras\" (got " +
                   Got(doc) + ")");

  // Neither marker: some other tool's JSON, not a Vantage layout missing a field.
  if (!doc.contains("version") && !doc.contains("format"))
    r.Fail("", std::string("not a Vantage layout file: it has neither \"format\": \"") +
                   kFormatName + "\" nor \"version\"");
  // A format other than ours is named before anything else is checked.
  if (const json* format = r.Optional(doc, "format")) {
    if (r.String(*format, "format") != kFormatName)
      r.Fail("format", std::string("not a layout file (got ") + Got(*format) +
                           ", expected \"" + kFormatName + "\")");
  }
  // The version first: a newer file gets "unsupported version", not "unknown key".
  Layout layout;
  const int64_t version = r.Integer(r.Required(doc, "", "version"), "version",
                                    std::numeric_limits<int64_t>::min());
  if (version < kOldestVersion || version > Layout::kCurrentVersion)
    r.Fail("version",
           "unsupported layout version (got " + std::to_string(version) +
               (kOldestVersion == Layout::kCurrentVersion
                    ? "; this build reads version " + std::to_string(kOldestVersion)
                    : "; this build reads versions " + std::to_string(kOldestVersion) +
                          " to " + std::to_string(Layout::kCurrentVersion)) +
               ")");
  layout.version = static_cast<int>(version);
  r.AllowedKeys(doc, "", {"format", "version", "scene", "metadata", "cameras"});
  if (const json* s = r.Optional(doc, "scene")) layout.scene = r.String(*s, "scene");
  if (const json* m = r.Optional(doc, "metadata"))
    layout.metadata = ReadMetadata(r, *m, "metadata");

  const json& cameras = r.Required(doc, "", "cameras");
  if (!cameras.is_array())
    r.Fail("cameras", "expected an array of cameras (got " + Got(cameras) + ")");
  std::unordered_map<std::string, size_t> first_use;
  for (size_t i = 0; i < cameras.size(); ++i) {
    const std::string path = CameraPath(i);
    PlacedCamera camera = ReadCamera(r, cameras[i], path);
    const auto [it, fresh] = first_use.emplace(camera.id, i);
    if (!fresh)
      r.Fail(path + ".id", "duplicate camera id (got \"" + camera.id +
                               "\", also used by " + CameraPath(it->second) + ")");
    layout.cameras.push_back(std::move(camera));
  }

  if (scene != nullptr)
    CheckAgainstScene(layout, *scene,
                      [&](const std::string& path, const std::string& problem) {
                        r.Fail(path, problem);
                      });
  return layout;
}

Layout LoadLayout(const std::string& path, const geometry::Scene* scene) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, 0, "", "is a folder, not a layout file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the layout file");
  if (const auto size = std::filesystem::file_size(path, ec);
      !ec && size > MaxInputFileBytes())
    throw InputError(path, 0, "",
                     "the layout file is larger than the limit of " +
                         FormatBytes(static_cast<double>(MaxInputFileBytes())) +
                         " (got " + FormatBytes(static_cast<double>(size)) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "cannot read the layout file");
  return FromJson(text.str(), path, scene);
}

std::string ValidateLayout(const Layout& layout) {
  if (layout.version < kOldestVersion || layout.version > Layout::kCurrentVersion)
    return "unsupported version " + std::to_string(layout.version);
  std::unordered_map<std::string, size_t> first_use;
  for (size_t i = 0; i < layout.cameras.size(); ++i) {
    const PlacedCamera& c = layout.cameras[i];
    const std::string path = CameraPath(i);
    if (c.id.empty()) return path + ": empty id";
    if (!first_use.emplace(c.id, i).second) return path + ": duplicate id " + c.id;
    if (!c.position.allFinite()) return path + ": position not finite";
    if (!std::isfinite(c.orientation.yaw) || !std::isfinite(c.orientation.pitch) ||
        !std::isfinite(c.orientation.roll))
      return path + ": orientation not finite";
    if (std::abs(c.orientation.pitch) > geometry::kPi / 2 + 1e-12)
      return path + ": pitch beyond +-90 deg";
    if (c.rail) {
      if (c.rail->rail_id.empty()) return path + ": empty rail id";
      const auto& s = c.rail->state;
      if (!std::isfinite(s.s) || !std::isfinite(s.pitch) || !std::isfinite(s.yaw_offset))
        return path + ": rail state not finite";
    }
    if (c.surface) {
      if (c.rail) return path + ": on a rail and on a surface";
      if (c.surface->surface_id.empty()) return path + ": empty surface id";
      const auto& s = c.surface->state;
      if (!std::isfinite(s.u) || !std::isfinite(s.v) || !std::isfinite(s.pitch) ||
          !std::isfinite(s.yaw_offset))
        return path + ": surface state not finite";
    }
  }
  for (const auto& [key, value] : layout.metadata.stats)
    if (!std::isfinite(value)) return "metadata.stats." + key + ": not finite";
  return {};
}

std::string ToJson(const Layout& layout) {
  if (const std::string problem = ValidateLayout(layout); !problem.empty())
    throw std::invalid_argument("ToJson: invalid layout: " + problem);
  using ojson = nlohmann::ordered_json;
  ojson doc;
  doc["format"] = kFormatName;
  doc["version"] = Layout::kCurrentVersion;
  doc["scene"] = layout.scene;
  const LayoutMetadata& m = layout.metadata;
  ojson meta = ojson::object();
  if (!m.method.empty()) meta["method"] = m.method;
  if (m.seed) meta["seed"] = *m.seed;
  if (m.lower_bound) meta["lower_bound"] = *m.lower_bound;
  if (!m.created_by.empty()) meta["created_by"] = m.created_by;
  if (!m.created_at.empty()) meta["created_at"] = m.created_at;
  if (!m.notes.empty()) meta["notes"] = m.notes;
  if (!m.stats.empty()) {
    ojson stats = ojson::object();
    for (const auto& [key, value] : m.stats) stats[key] = value;
    meta["stats"] = stats;
  }
  if (!meta.empty()) doc["metadata"] = meta;
  ojson cameras = ojson::array();
  for (const PlacedCamera& c : layout.cameras) {
    ojson cam;
    cam["id"] = c.id;
    cam["position"] = {c.position.x(), c.position.y(), c.position.z()};
    cam["yaw_deg"] = FileDegrees(c.orientation.yaw);
    cam["pitch_deg"] = FileDegrees(c.orientation.pitch);
    cam["roll_deg"] = FileDegrees(c.orientation.roll);
    if (c.rail) {
      cam["rail"] = {{"id", c.rail->rail_id},
                     {"s", c.rail->state.s},
                     {"pitch_deg", FileDegrees(c.rail->state.pitch)},
                     {"yaw_offset_deg", FileDegrees(c.rail->state.yaw_offset)}};
    }
    if (c.surface) {
      cam["surface"] = {{"id", c.surface->surface_id},
                        {"u", c.surface->state.u},
                        {"v", c.surface->state.v},
                        {"pitch_deg", FileDegrees(c.surface->state.pitch)},
                        {"yaw_offset_deg", FileDegrees(c.surface->state.yaw_offset)}};
    }
    cameras.push_back(std::move(cam));
  }
  doc["cameras"] = std::move(cameras);
  return JoinNumberArrays(doc.dump(2)) + "\n";
}

void SaveLayout(const Layout& layout, const std::string& path) {
  WriteFileAtomically(path, ToJson(layout));
}

void ValidateAgainstScene(const Layout& layout, const geometry::Scene& scene,
                          const std::string& file_for_messages) {
  CheckAgainstScene(layout, scene,
                    [&](const std::string& path, const std::string& problem) {
                      throw InputError(file_for_messages, 0, path, problem);
                    });
}

}  // namespace vantage::layout

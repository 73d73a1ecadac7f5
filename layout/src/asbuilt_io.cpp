// As-built files (YAML or JSON, docs/asbuilt-format.md) -> AsBuilt. Every
// problem is reported at the first place it is found, as
// `file:line: field.path: what is wrong (got X)`.

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "vantage/errors.hpp"
#include "vantage/geometry/detail/yaml_reader.hpp"
#include "vantage/geometry/pinhole.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/asbuilt.hpp"
#include "vantage/limits.hpp"

namespace vantage::layout {
namespace {

constexpr int kFormatVersion = 1;
constexpr double kUnitTolerance = 1e-3;        // quaternion norm, matrix orthonormality
constexpr double kPositionAgreement_m = 1e-3;  // `position` vs the matrix translation

using geometry::detail::Map;
using geometry::detail::MapStyle;
using geometry::detail::Value;

// As-built messages list the allowed keys (docs/asbuilt-format.md) and report a
// map's value on its own line.
constexpr MapStyle kStyle{.suggest_key = false, .value_on_key_line = false};

std::string Num(double v) { return geometry::detail::Num(v, 10); }

enum class Frame { kBody, kOptical };

Frame ParseFrame(const Value& f) {
  return f.OneOf({"body", "optical"}) == "body" ? Frame::kBody : Frame::kOptical;
}

// Nearest rotation to m (SVD); fails when m is not orthonormal within tolerance
// or is a reflection.
Eigen::Matrix3d CheckedRotation(const Eigen::Matrix3d& m, const Value& f) {
  const double off =
      (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > kUnitTolerance)
    f.Fail("the rotation part is not orthonormal: max |R^T R - I| = " + Num(off) +
           " (tolerance " + Num(kUnitTolerance) + ")");
  if (m.determinant() < 0.0)
    f.Fail("the rotation part is a reflection (determinant " + Num(m.determinant()) +
           ", expected +1)");
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

// A 4x4 matrix as nested lists (4 rows of 4), 16 numbers row-major, or an
// OpenCV-style map {rows: 4, cols: 4, data: [16 numbers], dt: ...}.
Eigen::Matrix4d ParseMatrix4(const Value& f) {
  Eigen::Matrix4d m;
  if (f.node().IsMap()) {
    std::optional<Value> data;
    double rows = 4, cols = 4;
    const Map members(f, {"rows", "cols", "dt", "data"}, kStyle);
    for (const auto& [key, value] : members.entries()) {
      if (key == "rows") rows = value.Number();
      if (key == "cols") cols = value.Number();
      if (key == "data") data = value;
    }
    if (rows != 4 || cols != 4)
      f.Fail("expected a 4 x 4 matrix (got " + Num(rows) + " x " + Num(cols) + ")");
    if (!data) f.Fail("missing key: data (16 numbers, row-major)");
    const std::vector<double> v = data->Numbers(16);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = v[4 * r + c];
    return m;
  }
  if (!f.node().IsSequence())
    f.FailGot("expected a 4 x 4 matrix: 4 lists of 4 numbers or 16 numbers");
  if (f.node().size() == 16) {
    const std::vector<double> v = f.Numbers(16);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = v[4 * r + c];
    return m;
  }
  if (f.node().size() != 4)
    f.FailGot("expected a 4 x 4 matrix: 4 lists of 4 numbers or 16 numbers");
  const std::vector<Value> rows = f.List();
  for (int r = 0; r < 4; ++r) {
    const std::vector<double> v = rows[r].Numbers(4);
    for (int c = 0; c < 4; ++c) m(r, c) = v[c];
  }
  return m;
}

// world_R_camera (body) from a rotation given in `frame`.
Eigen::Matrix3d ToBody(const Eigen::Matrix3d& world_R_given, Frame frame) {
  if (frame == Frame::kBody) return world_R_given;
  // world_R_body = world_R_optical * optical_R_body, optical_R_body = body_R_optical^T.
  return world_R_given * geometry::CameraRotationFromOptical().transpose();
}

AsBuiltCamera ParseCamera(const Value& f, Frame file_frame) {
  AsBuiltCamera cam;
  cam.line = f.line();
  std::optional<Value> id, position, ypr, quat_list, quat_map, w_T_c, c_T_w, frame_field;
  const Map members(f,
                    {"id", "position", "yaw_pitch_roll_deg", "quaternion_wxyz",
                     "quaternion", "world_T_camera", "camera_T_world", "frame", "notes"},
                    kStyle);
  for (const auto& [key, value] : members.entries()) {
    if (key == "id") id = value;
    if (key == "position") position = value;
    if (key == "yaw_pitch_roll_deg") ypr = value;
    if (key == "quaternion_wxyz") quat_list = value;
    if (key == "quaternion") quat_map = value;
    if (key == "world_T_camera") w_T_c = value;
    if (key == "camera_T_world") c_T_w = value;
    if (key == "frame") frame_field = value;
    if (key == "notes") value.String();
  }
  if (!id) f.Fail("missing key: id");
  cam.id = id->String();

  const int orientations = ypr.has_value() + quat_list.has_value() +
                           quat_map.has_value() + w_T_c.has_value() + c_T_w.has_value();
  if (orientations == 0)
    f.Fail("camera '" + cam.id +
           "' has no orientation: give one of yaw_pitch_roll_deg, quaternion_wxyz, "
           "quaternion, world_T_camera, camera_T_world");
  if (orientations > 1)
    f.Fail("camera '" + cam.id + "' has " + std::to_string(orientations) +
           " orientations: give exactly one of yaw_pitch_roll_deg, quaternion_wxyz, "
           "quaternion, world_T_camera, camera_T_world");
  const Frame frame = frame_field ? ParseFrame(*frame_field) : file_frame;
  if (ypr && frame_field && frame == Frame::kOptical)
    frame_field->Fail(
        "yaw_pitch_roll_deg is always in the body frame (x forward, y left, z up); "
        "frame: optical applies to quaternions and matrices only");

  std::optional<Eigen::Vector3d> matrix_position;
  const Value* matrix_field = nullptr;
  if (ypr) {
    const std::vector<double> v = ypr->Numbers(3);
    if (std::abs(v[1]) > 90.0)
      ypr->Fail("pitch must be in [-90, 90] deg (got " + Num(v[1]) + ")");
    cam.world_R_camera = geometry::RotationFromYpr(
        {geometry::DegToRad(v[0]), geometry::DegToRad(v[1]), geometry::DegToRad(v[2])});
  } else if (quat_list || quat_map) {
    double w = 0, x = 0, y = 0, z = 0;
    const Value& q = quat_list ? *quat_list : *quat_map;
    if (quat_list) {
      const std::vector<double> v = quat_list->Numbers(4);
      w = v[0], x = v[1], y = v[2], z = v[3];
    } else {
      int given = 0;
      const Map members(*quat_map, {"w", "x", "y", "z"}, kStyle);
      for (const auto& [key, value] : members.entries()) {
        ++given;
        const double n = value.Number();
        if (key == "w") w = n;
        if (key == "x") x = n;
        if (key == "y") y = n;
        if (key == "z") z = n;
      }
      if (given != 4) q.Fail("expected all of w, x, y, z");
    }
    const double norm = std::sqrt(w * w + x * x + y * y + z * z);
    if (std::abs(norm - 1.0) > kUnitTolerance)
      q.Fail("a rotation quaternion must have norm 1 (got norm " + Num(norm) +
             "; the order is w, x, y, z)");
    const Eigen::Quaterniond quat(w / norm, x / norm, y / norm, z / norm);
    cam.world_R_camera = ToBody(quat.toRotationMatrix(), frame);
  } else {
    matrix_field = w_T_c ? &*w_T_c : &*c_T_w;
    Eigen::Matrix4d m = ParseMatrix4(*matrix_field);
    const Eigen::RowVector4d last = m.row(3);
    if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
      matrix_field->Fail("the last row must be 0 0 0 1 (got " + Num(last[0]) + " " +
                         Num(last[1]) + " " + Num(last[2]) + " " + Num(last[3]) + ")");
    Eigen::Matrix3d r = CheckedRotation(m.topLeftCorner<3, 3>(), *matrix_field);
    Eigen::Vector3d t = m.topRightCorner<3, 1>();
    if (c_T_w) {  // invert: world_T_camera = [R^T | -R^T t]
      r.transposeInPlace();
      t = -r * t;
    }
    cam.world_R_camera = ToBody(r, frame);
    matrix_position = t;
  }

  if (position) {
    const std::vector<double> v = position->Numbers(3);
    cam.position = {v[0], v[1], v[2]};
    if (matrix_position &&
        (*matrix_position - cam.position).norm() > kPositionAgreement_m)
      position->Fail("disagrees with the translation of " + matrix_field->path() +
                     " by " + Num((*matrix_position - cam.position).norm()) +
                     " m (give one of them)");
  } else if (matrix_position) {
    cam.position = *matrix_position;
  } else {
    f.Fail("missing key: position (camera '" + cam.id + "')");
  }
  return cam;
}

}  // namespace

geometry::Pose AsBuiltCamera::world_T_camera() const {
  geometry::Pose pose = geometry::Pose::Identity();
  pose.linear() = world_R_camera;
  pose.translation() = position;
  return pose;
}

geometry::YawPitchRoll AsBuiltCamera::orientation() const {
  return geometry::YprFromRotation(world_R_camera);
}

const AsBuiltCamera* AsBuilt::Find(const std::string& id) const {
  for (const AsBuiltCamera& c : cameras)
    if (c.id == id) return &c;
  return nullptr;
}

// Free-form YAML: no key twice in one map, nested at most kMaxNestingDepth deep.
void CheckFreeForm(const std::string& file, const YAML::Node& node,
                   const std::string& path, int depth) {
  const int line = node.Mark().line + 1;
  if (depth > kMaxNestingDepth)
    throw vantage::InputError(file, line, path,
                              "nested deeper than the limit of " +
                                  std::to_string(kMaxNestingDepth) + " levels");
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i)
      CheckFreeForm(file, node[i], path + "[" + std::to_string(i) + "]", depth + 1);
  } else if (node.IsMap()) {
    std::map<std::string, int> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      const std::string name = key.IsScalar() ? key.Scalar() : "?";
      const int key_line = key.Mark().line + 1;
      const auto [at, fresh] = seen.emplace(name, key_line);
      if (!fresh)
        throw vantage::InputError(
            file, key_line, path + "." + name,
            "duplicate key (first given on line " + std::to_string(at->second) + ")");
      CheckFreeForm(file, it->second, path + "." + name, depth + 1);
    }
  }
}

AsBuilt ParseAsBuilt(const std::string& text, const std::string& name_for_messages) {
  const geometry::detail::Source source{name_for_messages, ""};
  const std::string& file = source.file;
  const YAML::Node root = geometry::detail::LoadYaml(
      text, file, "not valid YAML/JSON: ", "not valid YAML/JSON: ");
  if (!root.IsDefined() || root.IsNull())
    throw vantage::InputError(file, 1, "",
                              "the file is empty (expected a map with cameras)");
  const Value top(&source, root, "", 1);
  AsBuilt out;
  out.source = name_for_messages;
  Frame frame = Frame::kBody;
  std::optional<Value> cameras;
  const Map members(top, {"version", "frame", "cameras", "metadata"}, kStyle);
  for (const auto& [key, value] : members.entries()) {
    if (key == "version") {
      const double v = value.Number();
      if (v != kFormatVersion)
        value.Fail("unsupported version (got " + Num(v) + ", expected " +
                   std::to_string(kFormatVersion) + ")");
    }
    if (key == "frame") frame = ParseFrame(value);
    if (key == "cameras") cameras = value;
    // metadata: free-form (tool, date, operator...), kept out of the poses, but
    // a key given twice is still an error (YAML keeps one silently).
    if (key == "metadata") CheckFreeForm(file, value.node(), "metadata", 1);
  }
  if (!cameras) top.Fail("missing key: cameras");
  const std::vector<Value> items = cameras->List();
  if (items.empty()) cameras->Fail("expected at least one camera (got an empty list)");
  std::set<std::string> ids;
  for (const Value& item : items) {
    AsBuiltCamera cam = ParseCamera(item, frame);
    if (!ids.insert(cam.id).second)
      throw vantage::InputError(file, cam.line, item.path() + ".id",
                                "duplicate camera id (got \"" + cam.id + "\")");
    out.cameras.push_back(std::move(cam));
  }
  return out;
}

AsBuilt LoadAsBuilt(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw vantage::InputError(path, 0, "", "cannot open the as-built file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw vantage::InputError(path, 0, "", "cannot read the as-built file");
  return ParseAsBuilt(text.str(), path);
}

std::string AsBuiltToYaml(const AsBuilt& as_built, const std::string& header_comment) {
  std::ostringstream os;
  os << std::setprecision(9);
  if (!header_comment.empty()) {
    std::istringstream lines(header_comment);
    for (std::string line; std::getline(lines, line);) os << "# " << line << "\n";
  }
  os << "version: " << kFormatVersion << "\n";
  os << "frame: body\n";
  os << "cameras:\n";
  for (const AsBuiltCamera& c : as_built.cameras) {
    const geometry::YawPitchRoll ypr = c.orientation();
    // Quoted, so ids like "7" or "a: b" stay text.
    std::string id = "\"";
    for (char ch : c.id) {
      if (ch == '"' || ch == '\\') id += '\\';
      id += ch;
    }
    os << "  - id: " << id << "\"\n";
    os << "    position: [" << c.position.x() << ", " << c.position.y() << ", "
       << c.position.z() << "]\n";
    os << "    yaw_pitch_roll_deg: [" << geometry::RadToDeg(ypr.yaw) << ", "
       << geometry::RadToDeg(ypr.pitch) << ", " << geometry::RadToDeg(ypr.roll) << "]\n";
  }
  return os.str();
}

}  // namespace vantage::layout

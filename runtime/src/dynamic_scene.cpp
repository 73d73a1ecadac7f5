#include "vantage/runtime/dynamic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace vantage::runtime {
namespace {

using geometry::Pose;
using geometry::TriangleMesh;

void AddVertex(const Pose& world_T_local, const Eigen::Vector3d& p_local,
               TriangleMesh* mesh) {
  mesh->vertices.push_back((world_T_local * p_local).cast<float>());
}

// Triangles of a surface of revolution about the local z axis: `rings` are
// (radius scale, z) pairs from bottom to top; a ring of radius 0 is a pole.
// The section is an ellipse rx x ry scaled by the ring's factor.
TriangleMesh Revolve(const Pose& world_T_local, double rx, double ry,
                     const std::vector<std::pair<double, double>>& rings, int slices) {
  TriangleMesh mesh;
  std::vector<int> start;
  for (const auto& [scale, z] : rings) {
    start.push_back(static_cast<int>(mesh.vertices.size()));
    if (scale == 0.0) {
      AddVertex(world_T_local, {0.0, 0.0, z}, &mesh);
      continue;
    }
    for (int s = 0; s < slices; ++s) {
      const double a = 2.0 * std::numbers::pi * s / slices;
      AddVertex(world_T_local, {scale * rx * std::cos(a), scale * ry * std::sin(a), z},
                &mesh);
    }
  }
  for (size_t r = 0; r + 1 < rings.size(); ++r) {
    const bool pole0 = rings[r].first == 0.0, pole1 = rings[r + 1].first == 0.0;
    for (int s = 0; s < slices; ++s) {
      const int s1 = (s + 1) % slices;
      const int a0 = start[r] + (pole0 ? 0 : s), a1 = start[r] + (pole0 ? 0 : s1);
      const int b0 = start[r + 1] + (pole1 ? 0 : s), b1 = start[r + 1] + (pole1 ? 0 : s1);
      if (!pole0) mesh.triangles.emplace_back(a0, a1, b1);
      if (!pole1) mesh.triangles.emplace_back(a0, b1, b0);
    }
  }
  return mesh;
}

// Pose with origin `o` and local z along `dir` (unit).
Pose FrameAlong(const Eigen::Vector3d& o, const Eigen::Vector3d& dir) {
  Pose pose = Pose::Identity();
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir)
                      .toRotationMatrix();
  pose.translation() = o;
  return pose;
}

void AddBody(std::string name, BodyPart part, int object_id, TriangleMesh mesh,
             DynamicScene* scene) {
  mesh.name = name;
  scene->bodies.push_back({std::move(name), part, object_id, std::move(mesh)});
}

}  // namespace

bool IsPersonPart(BodyPart part) {
  return part != BodyPart::kQuadrotor && part != BodyPart::kOther;
}

size_t DynamicScene::num_triangles() const {
  size_t n = 0;
  for (const auto& b : bodies) n += b.mesh_world.num_triangles();
  return n;
}

TriangleMesh MakeBox(const Pose& world_T_box, const Eigen::Vector3d& half) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? half.x() : -half.x(),
                                 (i & 2) ? half.y() : -half.y(),
                                 (i & 4) ? half.z() : -half.z());
    AddVertex(world_T_box, corner, &mesh);
  }
  // Two triangles per face; corners indexed by bits (x, y, z).
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces) {
    mesh.triangles.emplace_back(f[0], f[1], f[2]);
    mesh.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return mesh;
}

TriangleMesh MakeEllipsoid(const Pose& world_T_body, const Eigen::Vector3d& radii,
                           int slices, int stacks) {
  std::vector<std::pair<double, double>> rings;
  for (int k = 0; k <= stacks; ++k) {
    const double polar = std::numbers::pi * (1.0 - static_cast<double>(k) / stacks);
    const double scale = (k == 0 || k == stacks) ? 0.0 : std::sin(polar);
    rings.emplace_back(scale, radii.z() * std::cos(polar));
  }
  return Revolve(world_T_body, radii.x(), radii.y(), rings, slices);
}

TriangleMesh MakeCapsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         double radius, int slices, int cap_stacks) {
  const Eigen::Vector3d axis = b - a;
  const double length = axis.norm();
  const Eigen::Vector3d dir =
      length > 0 ? Eigen::Vector3d(axis / length) : Eigen::Vector3d::UnitZ();
  std::vector<std::pair<double, double>> rings;
  rings.emplace_back(0.0, -radius);
  for (int k = 1; k <= cap_stacks; ++k) {  // bottom cap, up to the equator
    const double a_k =
        0.5 * std::numbers::pi * (1.0 - static_cast<double>(k) / cap_stacks);
    rings.emplace_back(std::cos(a_k), -radius * std::sin(a_k));
  }
  for (int k = 0; k < cap_stacks; ++k) {  // top cap, from the equator
    const double a_k = 0.5 * std::numbers::pi * static_cast<double>(k) / cap_stacks;
    rings.emplace_back(std::cos(a_k), length + radius * std::sin(a_k));
  }
  rings.emplace_back(0.0, length + radius);
  return Revolve(FrameAlong(a, dir), radius, radius, rings, slices);
}

TriangleMesh MakeCylinder(const Pose& world_T_body, double rx, double ry, double height,
                          int slices) {
  const double h = 0.5 * height;
  return Revolve(world_T_body, rx, ry, {{0.0, -h}, {1.0, -h}, {1.0, h}, {0.0, h}},
                 slices);
}

std::string PersonDimensions::validate() const {
  const std::pair<const char*, double> fields[] = {{"head_half_depth", head_half_depth},
                                                   {"head_half_width", head_half_width},
                                                   {"head_half_height", head_half_height},
                                                   {"neck_radius", neck_radius},
                                                   {"shoulder_width", shoulder_width},
                                                   {"torso_depth", torso_depth},
                                                   {"torso_length", torso_length},
                                                   {"upper_arm_length", upper_arm_length},
                                                   {"upper_arm_radius", upper_arm_radius},
                                                   {"forearm_length", forearm_length},
                                                   {"forearm_radius", forearm_radius},
                                                   {"hip_width", hip_width},
                                                   {"leg_radius", leg_radius},
                                                   {"foot_length", foot_length},
                                                   {"foot_height", foot_height},
                                                   {"foot_width", foot_width}};
  for (const auto& [name, value] : fields) {
    if (!(value > 0.0)) {
      std::ostringstream os;
      os << name << " must be > 0 (got " << value << ")";
      return os.str();
    }
  }
  if (!(nose_length >= 0.0)) return "nose_length must be >= 0";
  if (!(neck_length >= 0.0)) return "neck_length must be >= 0";
  return {};
}

double HeadCentreHeight(double height_m, const PersonDimensions& dims) {
  return height_m - dims.head_half_height;
}

void AddPerson(const PersonPose& pose, const PersonDimensions& d, int object_id,
               DynamicScene* scene) {
  // Person frame: origin at the head centre, x = facing, y = left, z up.
  Pose world_T_person = Pose::Identity();
  world_T_person.linear() =
      Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_T_person.translation() = pose.head_world;
  const auto at = [&](const Eigen::Vector3d& p_person) {
    Pose pose_local = world_T_person;
    pose_local.translation() = world_T_person * p_person;
    return pose_local;
  };
  const std::string prefix = "person" + std::to_string(object_id) + "/";

  AddBody(prefix + "head", BodyPart::kHead, object_id,
          MakeEllipsoid(world_T_person,
                        {d.head_half_depth, d.head_half_width, d.head_half_height}),
          scene);
  if (d.nose_length > 0.0) {
    // Sunk 1 cm into the ellipsoid so it attaches at any head size.
    const double half_len = 0.5 * d.nose_length + 0.005;
    AddBody(prefix + "nose", BodyPart::kHead, object_id,
            MakeBox(at({d.head_half_depth - 0.01 + half_len - 0.005, 0.0, -0.02}),
                    {half_len, 0.015, 0.022}),
            scene);
  }
  const double z_shoulder = -d.head_half_height - d.neck_length;
  AddBody(prefix + "neck", BodyPart::kNeck, object_id,
          MakeCapsule(world_T_person * Eigen::Vector3d(0, 0, -0.6 * d.head_half_height),
                      world_T_person * Eigen::Vector3d(0, 0, z_shoulder - 0.05),
                      d.neck_radius),
          scene);
  AddBody(prefix + "torso", BodyPart::kTorso, object_id,
          MakeCylinder(at({0.0, 0.0, z_shoulder - 0.5 * d.torso_length}),
                       0.5 * d.torso_depth, 0.5 * d.shoulder_width, d.torso_length),
          scene);

  // Arms: straight, abducted by `raise` in the frontal (y-z) plane.
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;  // 0 = left (+y)
    const double raise = side == 0 ? pose.left_arm_raise : pose.right_arm_raise;
    const Eigen::Vector3d joint(
        0.0, sign * (0.5 * d.shoulder_width + 0.8 * d.upper_arm_radius),
        z_shoulder - 0.05);
    const Eigen::Vector3d dir(0.0, sign * std::sin(raise), -std::cos(raise));
    const Eigen::Vector3d elbow = joint + d.upper_arm_length * dir;
    const Eigen::Vector3d hand = elbow + d.forearm_length * dir;
    const std::string side_name = side == 0 ? "left_" : "right_";
    AddBody(
        prefix + side_name + "upper_arm", BodyPart::kUpperArm, object_id,
        MakeCapsule(world_T_person * joint, world_T_person * elbow, d.upper_arm_radius),
        scene);
    AddBody(prefix + side_name + "forearm", BodyPart::kForearm, object_id,
            MakeCapsule(world_T_person * elbow, world_T_person * hand, d.forearm_radius),
            scene);
  }

  // Legs reach down to the floor (or stay short when the floor is too high).
  const double z_hip = z_shoulder - d.torso_length + 0.05;
  const double z_floor = std::min(pose.floor_z - pose.head_world.z(), z_hip - 0.2);
  const double z_ankle = z_floor + d.foot_height;
  for (int side = 0; side < 2; ++side) {
    const double y = (side == 0 ? 0.5 : -0.5) * d.hip_width;
    const std::string side_name = side == 0 ? "left_" : "right_";
    AddBody(prefix + side_name + "leg", BodyPart::kLeg, object_id,
            MakeCapsule(world_T_person * Eigen::Vector3d(0, y, z_hip),
                        world_T_person * Eigen::Vector3d(0, y, z_ankle + d.leg_radius),
                        d.leg_radius),
            scene);
    const double heel = 0.06;  // foot behind the ankle axis
    AddBody(prefix + side_name + "foot", BodyPart::kFoot, object_id,
            MakeBox(at({0.5 * d.foot_length - heel, y, z_floor + 0.5 * d.foot_height}),
                    {0.5 * d.foot_length, 0.5 * d.foot_width, 0.5 * d.foot_height}),
            scene);
  }
  scene->persons.push_back({object_id, pose.head_world, pose.yaw});
}

void AddScriptedPerson(const PersonScript& script, double time_s, int object_id,
                       DynamicScene* scene) {
  const PersonState state = script.StateAt(time_s);
  const std::vector<Capsule> parts = script.BodyParts(state);
  const std::string prefix = "person" + std::to_string(object_id) + "/";
  for (size_t i = 0; i < parts.size(); ++i) {
    const Capsule& c = parts[i];
    // PersonScript's order: head, torso, left arm, right arm, left leg, right leg.
    static constexpr BodyPart kParts[] = {BodyPart::kHead,     BodyPart::kTorso,
                                          BodyPart::kUpperArm, BodyPart::kUpperArm,
                                          BodyPart::kLeg,      BodyPart::kLeg};
    static constexpr const char* kNames[] = {"head",      "torso",    "left_arm",
                                             "right_arm", "left_leg", "right_leg"};
    const BodyPart part = i < std::size(kParts) ? kParts[i] : BodyPart::kTorso;
    const std::string name =
        i < std::size(kNames) ? kNames[i] : "part" + std::to_string(i);
    TriangleMesh mesh = (c.a - c.b).norm() < 1e-9
                            ? MakeEllipsoid(Pose(Eigen::Translation3d(c.a)),
                                            Eigen::Vector3d::Constant(c.radius_m))
                            : MakeCapsule(c.a, c.b, c.radius_m);
    AddBody(prefix + name, part, object_id, std::move(mesh), scene);
  }
  scene->persons.push_back({object_id, state.head_world, state.yaw});
}

std::string QuadrotorShape::validate() const {
  if (!(sheet_radius > 0.0)) return "sheet_radius must be > 0";
  if (!(sheet_thickness > 0.0)) return "sheet_thickness must be > 0";
  if (!(body_half_x > 0.0 && body_half_y > 0.0 && body_half_z > 0.0))
    return "body half extents must be > 0";
  if (!(motor_radius > 0.0 && motor_height > 0.0 && motor_diagonal > 0.0))
    return "motor dimensions must be > 0";
  return {};
}

void AddQuadrotor(const Pose& world_T_body, const QuadrotorShape& s, int object_id,
                  DynamicScene* scene) {
  const std::string prefix = "quadrotor" + std::to_string(object_id) + "/";
  TriangleMesh mesh =
      MakeCylinder(world_T_body, s.sheet_radius, s.sheet_radius, s.sheet_thickness, 32);
  const double z_under = -0.5 * s.sheet_thickness;
  Pose world_T_part = world_T_body;
  world_T_part.translation() =
      world_T_body * Eigen::Vector3d(0, 0, z_under - s.body_half_z);
  mesh.Append(MakeBox(world_T_part, {s.body_half_x, s.body_half_y, s.body_half_z}));
  const double m = 0.5 * s.motor_diagonal / std::numbers::sqrt2;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p((i & 1) ? m : -m, (i & 2) ? m : -m,
                            z_under - 0.5 * s.motor_height);
    world_T_part.translation() = world_T_body * p;
    mesh.Append(
        MakeCylinder(world_T_part, s.motor_radius, s.motor_radius, s.motor_height, 8));
  }
  AddBody(prefix + "body", BodyPart::kQuadrotor, object_id, std::move(mesh), scene);
  scene->quadrotors.push_back({object_id, world_T_body.translation()});
}

void AddBox(const Pose& world_T_box, const Eigen::Vector3d& half, std::string name,
            DynamicScene* scene) {
  AddBody(std::move(name), BodyPart::kOther, -1, MakeBox(world_T_box, half), scene);
}

void AddEnclosure(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy,
                  double floor_z, double ceiling_z, geometry::Room* room, double t) {
  const Eigen::Vector2d c = 0.5 * (min_xy + max_xy);
  const Eigen::Vector2d h = 0.5 * (max_xy - min_xy);
  const double zc = 0.5 * (floor_z + ceiling_z), zh = 0.5 * (ceiling_z - floor_z);
  const auto box = [&](std::string name, Eigen::Vector3d center, Eigen::Vector3d half) {
    geometry::Box b;
    b.name = std::move(name);
    b.center = center;
    b.half_extents = half;
    room->boxes.push_back(b);
  };
  box("floor", {c.x(), c.y(), floor_z - 0.5 * t}, {h.x() + t, h.y() + t, 0.5 * t});
  box("ceiling", {c.x(), c.y(), ceiling_z + 0.5 * t}, {h.x() + t, h.y() + t, 0.5 * t});
  box("wall_x_min", {min_xy.x() - 0.5 * t, c.y(), zc}, {0.5 * t, h.y() + t, zh});
  box("wall_x_max", {max_xy.x() + 0.5 * t, c.y(), zc}, {0.5 * t, h.y() + t, zh});
  box("wall_y_min", {c.x(), min_xy.y() - 0.5 * t, zc}, {h.x(), 0.5 * t, zh});
  box("wall_y_max", {c.x(), max_xy.y() + 0.5 * t, zc}, {h.x(), 0.5 * t, zh});
}

}  // namespace vantage::runtime

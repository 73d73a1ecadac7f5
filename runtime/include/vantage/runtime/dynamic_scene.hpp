#pragma once
// The moving part of a simulated scene: bodies (person parts, quadrotors) as
// triangle meshes in the world frame (m) at one instant. The depth-camera
// simulator renders them on top of the static room; each body carries the
// ground truth that tests and accuracy reports compare detections with.
//
// Two person models: PersonScript's capsule body (runtime core; what the
// simulator runs) via AddScriptedPerson, and a more detailed body here (elliptic
// torso, ellipsoid head with a nose, arms, legs, feet) driven by a head pose via
// AddPerson. Plain data, const => thread-safe.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vantage/geometry/pose.hpp"
#include "vantage/geometry/room.hpp"
#include "vantage/runtime/person_script.hpp"

namespace vantage::runtime {

enum class BodyPart : uint8_t {
  kHead,
  kNeck,
  kTorso,
  kUpperArm,
  kForearm,
  kLeg,
  kFoot,
  kQuadrotor,
  kOther,
};

bool IsPersonPart(BodyPart part);

struct SceneBody {
  std::string name;  // e.g. "person0/head"
  BodyPart part = BodyPart::kOther;
  int object_id = 0;                  // which person / quadrotor it belongs to
  geometry::TriangleMesh mesh_world;  // m, world frame
};

// Ground truth of one person at the scene's instant.
struct PersonTruth {
  int object_id = 0;
  Eigen::Vector3d head_world = Eigen::Vector3d::Zero();  // head centre, m
  double yaw = 0.0;  // facing direction, rad from world x, CCW (Detection::yaw)
};

struct QuadrotorTruth {
  int object_id = 0;
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();  // body centre, m
};

struct DynamicScene {
  double time_s = 0.0;
  std::vector<SceneBody> bodies;
  std::vector<PersonTruth> persons;
  std::vector<QuadrotorTruth> quadrotors;

  size_t num_triangles() const;
};

// ---- triangulated primitives (world frame, m) -------------------------------

// Box of half extents `half` centred at world_T_box's origin.
geometry::TriangleMesh MakeBox(const geometry::Pose& world_T_box,
                               const Eigen::Vector3d& half);
// Ellipsoid with semi-axes `radii` along world_T_body's axes; `slices` around z,
// `stacks` from pole to pole (>= 3 and >= 2).
geometry::TriangleMesh MakeEllipsoid(const geometry::Pose& world_T_body,
                                     const Eigen::Vector3d& radii, int slices = 16,
                                     int stacks = 10);
// Capsule (cylinder with hemispherical caps) of radius r around segment a-b.
geometry::TriangleMesh MakeCapsule(const Eigen::Vector3d& a_world,
                                   const Eigen::Vector3d& b_world, double radius,
                                   int slices = 12, int cap_stacks = 3);
// Closed cylinder along world_T_body's z, elliptic section rx x ry, height h
// centred at the origin.
geometry::TriangleMesh MakeCylinder(const geometry::Pose& world_T_body, double rx,
                                    double ry, double height, int slices = 24);

// ---- person ------------------------------------------------------------------

// Body dimensions (m) of an average adult; every field has a default.
struct PersonDimensions {
  double head_half_depth = 0.10;    // front-back semi-axis of the head ellipsoid
  double head_half_width = 0.08;    // left-right semi-axis
  double head_half_height = 0.115;  // vertical semi-axis
  double nose_length = 0.025;       // protrusion in front of the head
  double neck_length = 0.07;        // chin to shoulder line
  double neck_radius = 0.055;
  double shoulder_width = 0.40;  // torso width at the shoulders
  double torso_depth = 0.22;     // front-back
  double torso_length = 0.55;    // shoulders to hips
  double upper_arm_length = 0.30;
  double upper_arm_radius = 0.045;
  double forearm_length = 0.30;  // elbow to fingertips
  double forearm_radius = 0.04;
  double hip_width = 0.20;  // between the leg axes
  double leg_radius = 0.07;
  double foot_length = 0.25;
  double foot_height = 0.08;
  double foot_width = 0.10;

  std::string validate() const;
};

// Pose of the whole body, driven by the head (the paper: the person turns with
// the whole body). The feet are torso_length + neck + legs below the head; the
// legs stretch to reach `floor_z` when it is below the hips.
struct PersonPose {
  Eigen::Vector3d head_world = Eigen::Vector3d(0, 0, 1.635);  // head centre, m
  double yaw = 0.0;              // facing direction, rad from world x, CCW
  double floor_z = 0.0;          // m
  double left_arm_raise = 0.0;   // rad, 0 = hanging, pi/2 = sideways horizontal,
  double right_arm_raise = 0.0;  // pi = straight up (abduction in the frontal plane)
};

// Head centre height for a person of `height_m` (top of head above the floor).
double HeadCentreHeight(double height_m, const PersonDimensions& dims = {});

// Appends the person's bodies and ground truth to `scene`.
void AddPerson(const PersonPose& pose, const PersonDimensions& dims, int object_id,
               DynamicScene* scene);

// PersonScript's body at time t (head sphere, torso, arm and leg capsules) with
// its ground truth (head joint, facing yaw).
void AddScriptedPerson(const PersonScript& script, double time_s, int object_id,
                       DynamicScene* scene);

// ---- quadrotor -----------------------------------------------------------------

// A Crazyflie 2.0 with the paper's paper sheet on top (paper 001, Fig. 11): a thin
// disc of ~10 cm span, the PCB and four motor pods below it.
struct QuadrotorShape {
  double sheet_radius = 0.05;      // m; span 2 r
  double sheet_thickness = 0.006;  // m
  double body_half_x = 0.03;       // PCB + battery below the sheet
  double body_half_y = 0.02;
  double body_half_z = 0.008;
  double motor_radius = 0.0045;  // pods at the 92 mm motor diagonal
  double motor_height = 0.02;
  double motor_diagonal = 0.092;
  std::string validate() const;
};

// Appends a quadrotor whose body frame (x forward, z up) is world_T_body; the
// truth position is the body origin, the centre of the sheet (PCB and motors
// hang below it).
void AddQuadrotor(const geometry::Pose& world_T_body, const QuadrotorShape& shape,
                  int object_id, DynamicScene* scene);

// Any box-shaped clutter (e.g. the 30 cm box the quadrotor detector must reject).
void AddBox(const geometry::Pose& world_T_box, const Eigen::Vector3d& half,
            std::string name, DynamicScene* scene);

// ---- static surroundings --------------------------------------------------------

// A closed room for simulation: floor slab (top at floor_z), four walls and a
// ceiling around the floor rectangle [min_xy, max_xy], wall_thickness thick,
// appended to `room` as boxes. The seed lab's scene has an empty room; a depth
// camera needs something behind the person.
void AddEnclosure(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy,
                  double floor_z, double ceiling_z, geometry::Room* room,
                  double wall_thickness = 0.1);

// ---- time-varying scenes ----------------------------------------------------------

// The scene at time t. const => thread-safe (cameras render concurrently).
class SceneSource {
 public:
  virtual ~SceneSource() = default;
  virtual DynamicScene At(double time_s) const = 0;
};

// A SceneSource from a function (must itself be thread-safe).
class FunctionSceneSource : public SceneSource {
 public:
  explicit FunctionSceneSource(std::function<DynamicScene(double)> fn)
      : fn_(std::move(fn)) {}
  DynamicScene At(double time_s) const override { return fn_(time_s); }

 private:
  std::function<DynamicScene(double)> fn_;
};

}  // namespace vantage::runtime

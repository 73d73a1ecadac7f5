#pragma once
// A scripted person for simulation and tests: a simple articulated body (head,
// torso, arms, legs; the 15 OpenNI joints) that stands, turns in place with the
// whole body, walks straight between points facing the way it walks (~1 m/s,
// swinging arms and legs), and raises a hand. Ground truth at any time t.
// Immutable after construction => const methods are thread-safe.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vantage/geometry/units.hpp"
#include "vantage/runtime/skeleton.hpp"

namespace vantage::runtime {

enum class Side { kLeft, kRight };

struct BodyDimensions {
  double height_m = 1.75;  // top of the head
  double head_radius_m = 0.11;
  double shoulder_height_m = 1.45;
  double shoulder_width_m = 0.40;
  double hip_height_m = 0.92;
  double hip_width_m = 0.28;
  double arm_length_m = 0.65;  // shoulder to hand
  double torso_radius_m = 0.15;
  double limb_radius_m = 0.05;
  double step_length_m = 0.7;   // sets the gait frequency
  double arm_swing_rad = 0.35;  // amplitude while walking
  std::string validate() const;
};

struct PersonAction {
  enum class Type { kWalkTo, kTurnTo, kStand, kRaiseHand };
  Type type = Type::kStand;
  Eigen::Vector2d target_xy = Eigen::Vector2d::Zero();  // kWalkTo, m
  double speed_mps = 0.0;    // kWalkTo; 0 = the script's walk speed
  double yaw = 0.0;          // kTurnTo, rad; turns the shorter way (pi: CCW)
  double duration_s = 0.0;   // kStand; kRaiseHand: time held up
  Side side = Side::kRight;  // kRaiseHand

  static PersonAction WalkTo(const Eigen::Vector2d& xy, double speed_mps = 0.0);
  static PersonAction TurnTo(double yaw);
  static PersonAction Stand(double duration_s);
  static PersonAction RaiseHand(Side side, double hold_s);
};

struct PersonScriptSpec {
  Eigen::Vector2d start_xy = Eigen::Vector2d::Zero();  // m, world floor
  double start_yaw = 0.0;                              // rad, facing direction
  double walk_speed_mps = 1.0;
  double turn_rate = geometry::DegToRad(90.0);  // rad/s
  double arm_raise_s = 0.5;                     // time to raise (and lower) an arm
  BodyDimensions body;
  std::vector<PersonAction> actions;
  std::string validate() const;
};

struct PersonState {
  double time_s = 0.0;
  Eigen::Vector2d floor_xy = Eigen::Vector2d::Zero();  // body centre on the floor
  double yaw = 0.0;        // whole-body facing, rad in (-pi, pi]
  double speed_mps = 0.0;  // current walking speed
  Eigen::Vector3d head_world = Eigen::Vector3d::Zero();
  Skeleton skeleton;
};

// A sphere when a == b.
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

class PersonScript {
 public:
  // Precondition: spec.validate() is empty.
  explicit PersonScript(const PersonScriptSpec& spec);

  double duration_s() const;
  // Ground truth at t (clamped to [0, duration_s()]).
  PersonState StateAt(double t) const;
  // Head sphere, torso, two arms, two legs: for depth rendering.
  std::vector<Capsule> BodyParts(const PersonState& state) const;
  const PersonScriptSpec& spec() const { return spec_; }

 private:
  enum class Kind { kWalk, kTurn, kStand, kRaise };
  struct Segment {
    Kind kind = Kind::kStand;
    double t0 = 0.0, t1 = 0.0;
    Eigen::Vector2d xy0 = Eigen::Vector2d::Zero(), xy1 = Eigen::Vector2d::Zero();
    double yaw0 = 0.0, yaw1 = 0.0;  // yaw1 unwrapped: yaw0 + signed turn
    double distance0 = 0.0;         // walked before this segment (gait phase)
    Side side = Side::kRight;
  };
  Skeleton Pose(const Eigen::Vector2d& xy, double yaw, double gait_phase, double swing,
                double left_raise, double right_raise) const;

  PersonScriptSpec spec_;
  std::vector<Segment> segments_;
};

// The longest simulated time the memory budget (vantage/limits.hpp) holds at
// the highest control rate (500 Hz: one log row, its CSV line and metric samples
// per tick), s.
double MaxScriptDurationS();

// The paper 001 experiment (Fig. 15) inside the area [area_min, area_max] (floor
// xy, m): stand points near the middle of each side facing inwards, visited in
// turn, then the centre, turning to pi/2, -pi, pi/2, 0 and finishing at pi/2;
// every stand lasts `stand_s`. The figure's marker positions and the stand
// times are not given in the text: these points keep the goal 1.5 m in front
// inside areas >= 3 m wide; the stand time is our reading (the goal-following
// error depends strongly on it; SimulationOptions::stand_s says why 20 s).
PersonScriptSpec PaperExperimentScript(const Eigen::Vector2d& area_min,
                                       const Eigen::Vector2d& area_max,
                                       double stand_s = 20.0);

// YAML person script:
//   start: {x: 0.5, y: 1.75, yaw_deg: 0}
//   walk_speed_mps: 1.0       # optional
//   turn_rate_deg_s: 90       # optional
//   arm_raise_s: 0.5          # optional
//   body: {height_m: 1.75}    # optional
//   actions:
//     - walk_to: [1.5, 0.6]   # optional speed_mps
//     - turn_to_deg: 90
//     - stand_s: 3
//     - raise_hand: right     # optional hold_s (default 1)
// Numbers are plain YAML numbers (a quoted "1" is text and rejected); every key
// at most once. Throws vantage::InputError (`file:line: field: problem (got
// X)`, unknown keys with a "did you mean") on bad input.
//
// Resource limits (docs/resources.md): positions within +-kMaxCoordinateM, and
// the whole script (stands, holds, walks at their speed, turns at the turn
// rate) at most MaxScriptDurationS(); the action that passes it is named.
PersonScriptSpec LoadPersonScript(const std::string& path);
PersonScriptSpec ParsePersonScript(const std::string& yaml_text,
                                   const std::string& name_for_messages);

}  // namespace vantage::runtime

#include "vantage/runtime/person_script.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "option_errors.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/detail/yaml_reader.hpp"
#include "vantage/limits.hpp"
#include "vantage/runtime/metrics.hpp"

namespace vantage::runtime {

using geometry::DegToRad;
using geometry::kPi;
using geometry::WrapAngle;

std::string BodyDimensions::validate() const {
  detail::OptionErrors errors;
  errors.Positive("height_m", height_m);
  errors.Positive("head_radius_m", head_radius_m);
  errors.Positive("shoulder_height_m", shoulder_height_m);
  errors.Positive("shoulder_width_m", shoulder_width_m);
  errors.Positive("hip_height_m", hip_height_m);
  errors.Positive("hip_width_m", hip_width_m);
  errors.Positive("arm_length_m", arm_length_m);
  errors.Positive("torso_radius_m", torso_radius_m);
  errors.Positive("limb_radius_m", limb_radius_m);
  errors.Positive("step_length_m", step_length_m);
  errors.InRange("arm_swing_rad", arm_swing_rad, 0.0, 0.5 * kPi, "[0, pi/2)");
  if (!(hip_height_m < shoulder_height_m &&
        shoulder_height_m < height_m - 2.0 * head_radius_m))
    errors.stream()
        << "need hip_height_m < shoulder_height_m < height_m - 2 head_radius_m; ";
  return errors.str();
}

PersonAction PersonAction::WalkTo(const Eigen::Vector2d& xy, double speed_mps) {
  PersonAction a;
  a.type = Type::kWalkTo;
  a.target_xy = xy;
  a.speed_mps = speed_mps;
  return a;
}
PersonAction PersonAction::TurnTo(double yaw) {
  PersonAction a;
  a.type = Type::kTurnTo;
  a.yaw = yaw;
  return a;
}
PersonAction PersonAction::Stand(double duration_s) {
  PersonAction a;
  a.type = Type::kStand;
  a.duration_s = duration_s;
  return a;
}
PersonAction PersonAction::RaiseHand(Side side, double hold_s) {
  PersonAction a;
  a.type = Type::kRaiseHand;
  a.side = side;
  a.duration_s = hold_s;
  return a;
}

std::string PersonScriptSpec::validate() const {
  detail::OptionErrors errors;
  std::ostringstream& err = errors.stream();
  if (!start_xy.allFinite()) err << "start_xy must be finite; ";
  if (!std::isfinite(start_yaw)) err << "start_yaw must be finite; ";
  errors.Above("walk_speed_mps", walk_speed_mps, 0.0);
  errors.Above("turn_rate", turn_rate, 0.0);
  errors.Above("arm_raise_s", arm_raise_s, 0.0);
  errors.Nested("body", body.validate());
  for (size_t i = 0; i < actions.size(); ++i) {
    const PersonAction& a = actions[i];
    if (a.type == PersonAction::Type::kWalkTo &&
        (!a.target_xy.allFinite() || !(a.speed_mps >= 0.0)))
      err << "actions[" << i << "]: walk_to needs a finite target and speed >= 0; ";
    if (a.type == PersonAction::Type::kTurnTo && !std::isfinite(a.yaw))
      err << "actions[" << i << "]: turn_to needs a finite yaw; ";
    if ((a.type == PersonAction::Type::kStand ||
         a.type == PersonAction::Type::kRaiseHand) &&
        !(a.duration_s >= 0.0 && std::isfinite(a.duration_s)))
      err << "actions[" << i << "]: duration must be >= 0 (got " << a.duration_s << "); ";
  }
  return errors.str();
}

PersonScript::PersonScript(const PersonScriptSpec& spec) : spec_(spec) {
  assert(spec_.validate().empty());
  double t = 0.0, yaw = WrapAngle(spec_.start_yaw), walked = 0.0;
  Eigen::Vector2d xy = spec_.start_xy;
  auto push = [&](Kind kind, double duration) -> Segment& {
    Segment s;
    s.kind = kind;
    s.t0 = t;
    s.t1 = t + duration;
    s.xy0 = s.xy1 = xy;
    s.yaw0 = s.yaw1 = yaw;
    s.distance0 = walked;
    segments_.push_back(s);
    t = s.t1;
    return segments_.back();
  };
  auto turn_to = [&](double target) {
    const double delta = WrapAngle(target - yaw);
    if (std::abs(delta) < 1e-12) return;
    Segment& s = push(Kind::kTurn, std::abs(delta) / spec_.turn_rate);
    s.yaw1 = yaw + delta;
    yaw = WrapAngle(target);
  };
  for (const PersonAction& a : spec_.actions) {
    switch (a.type) {
      case PersonAction::Type::kWalkTo: {
        const Eigen::Vector2d d = a.target_xy - xy;
        const double length = d.norm();
        if (length < 1e-12) break;
        turn_to(std::atan2(d.y(), d.x()));
        const double speed = a.speed_mps > 0.0 ? a.speed_mps : spec_.walk_speed_mps;
        Segment& s = push(Kind::kWalk, length / speed);
        s.xy1 = a.target_xy;
        xy = a.target_xy;
        walked += length;
        break;
      }
      case PersonAction::Type::kTurnTo:
        turn_to(a.yaw);
        break;
      case PersonAction::Type::kStand:
        if (a.duration_s > 0.0) push(Kind::kStand, a.duration_s);
        break;
      case PersonAction::Type::kRaiseHand: {
        Segment& s = push(Kind::kRaise, 2.0 * spec_.arm_raise_s + a.duration_s);
        s.side = a.side;
        break;
      }
    }
  }
}

double PersonScript::duration_s() const {
  return segments_.empty() ? 0.0 : segments_.back().t1;
}

Skeleton PersonScript::Pose(const Eigen::Vector2d& xy, double yaw, double phase,
                            double swing, double left_raise, double right_raise) const {
  const BodyDimensions& b = spec_.body;
  const Eigen::Vector3d base(xy.x(), xy.y(), 0.0);
  const Eigen::Vector3d f(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d l(-std::sin(yaw), std::cos(yaw), 0.0);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  Skeleton s;
  s[Joint::kHead] = base + (b.height_m - b.head_radius_m) * z;
  s[Joint::kNeck] = base + (b.height_m - 2.0 * b.head_radius_m) * z;
  s[Joint::kTorso] = base + 0.5 * (b.hip_height_m + b.shoulder_height_m) * z;
  const Eigen::Vector3d shoulder_c = base + b.shoulder_height_m * z;
  const Eigen::Vector3d hip_c = base + b.hip_height_m * z;
  s[Joint::kLeftShoulder] = shoulder_c + 0.5 * b.shoulder_width_m * l;
  s[Joint::kRightShoulder] = shoulder_c - 0.5 * b.shoulder_width_m * l;
  s[Joint::kLeftHip] = hip_c + 0.5 * b.hip_width_m * l;
  s[Joint::kRightHip] = hip_c - 0.5 * b.hip_width_m * l;

  // Arms: raised sideways by angle theta (0 down, pi straight up), swung in the
  // sagittal plane by beta; the two are orthogonal so the direction stays unit.
  auto arm = [&](Joint shoulder, Joint elbow, Joint hand, double side, double theta,
                 double beta) {
    const Eigen::Vector3d dir =
        std::sin(theta) * side * l +
        std::cos(theta) * (std::sin(beta) * f - std::cos(beta) * z);
    s[elbow] = s[shoulder] + 0.5 * b.arm_length_m * dir;
    s[hand] = s[shoulder] + b.arm_length_m * dir;
  };
  const double beta = swing * b.arm_swing_rad * std::sin(phase);
  arm(Joint::kLeftShoulder, Joint::kLeftElbow, Joint::kLeftHand, 1.0, left_raise, -beta);
  arm(Joint::kRightShoulder, Joint::kRightElbow, Joint::kRightHand, -1.0, right_raise,
      beta);

  // Legs: feet swing forward/back by half a step, opposite to the same-side arm.
  const double foot_height = 0.05;
  auto leg = [&](Joint hip, Joint knee, Joint foot, double offset) {
    const Eigen::Vector3d hip_floor(s[hip].x(), s[hip].y(), foot_height);
    s[foot] = hip_floor + offset * f;
    s[knee] = 0.5 * (s[hip] + s[foot]) + 0.03 * f;
  };
  const double o = swing * 0.5 * b.step_length_m * std::sin(phase);
  leg(Joint::kLeftHip, Joint::kLeftKnee, Joint::kLeftFoot, o);
  leg(Joint::kRightHip, Joint::kRightKnee, Joint::kRightFoot, -o);
  return s;
}

PersonState PersonScript::StateAt(double t_in) const {
  PersonState st;
  const double t = std::clamp(t_in, 0.0, duration_s());
  st.time_s = t;
  Eigen::Vector2d xy = spec_.start_xy;
  double yaw = spec_.start_yaw, walked = 0.0, swing = 0.0;
  double raise[2] = {0.0, 0.0};  // left, right
  if (!segments_.empty()) {
    auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                               [](double v, const Segment& s) { return v < s.t0; });
    const Segment& s = *(it == segments_.begin() ? it : std::prev(it));
    const double span = s.t1 - s.t0;
    const double u = span > 0.0 ? std::clamp((t - s.t0) / span, 0.0, 1.0) : 1.0;
    xy = s.xy0 + u * (s.xy1 - s.xy0);
    yaw = s.yaw0 + u * (s.yaw1 - s.yaw0);
    walked = s.distance0;
    if (s.kind == Kind::kWalk) {
      const double length = (s.xy1 - s.xy0).norm();
      walked += u * length;
      swing = 1.0;
      if (u < 1.0) st.speed_mps = length / span;
    } else if (s.kind == Kind::kRaise) {
      const double r = spec_.arm_raise_s;
      const double tau = t - s.t0;
      const double hold = span - 2.0 * r;
      double theta = kPi;
      if (tau < r)
        theta = kPi * tau / r;
      else if (tau > r + hold)
        theta = kPi * std::max(0.0, 1.0 - (tau - r - hold) / r);
      raise[s.side == Side::kLeft ? 0 : 1] = theta;
    }
  }
  st.floor_xy = xy;
  st.yaw = WrapAngle(yaw);
  const double phase = kPi * walked / spec_.body.step_length_m;
  st.skeleton = Pose(xy, st.yaw, phase, swing, raise[0], raise[1]);
  st.head_world = st.skeleton[Joint::kHead];
  return st;
}

std::vector<Capsule> PersonScript::BodyParts(const PersonState& st) const {
  const BodyDimensions& b = spec_.body;
  const Skeleton& s = st.skeleton;
  const Eigen::Vector3d hip_c = 0.5 * (s[Joint::kLeftHip] + s[Joint::kRightHip]);
  return {
      {s[Joint::kHead], s[Joint::kHead], b.head_radius_m},
      {hip_c, s[Joint::kNeck], b.torso_radius_m},
      {s[Joint::kLeftShoulder], s[Joint::kLeftHand], b.limb_radius_m},
      {s[Joint::kRightShoulder], s[Joint::kRightHand], b.limb_radius_m},
      {s[Joint::kLeftHip], s[Joint::kLeftFoot], 1.4 * b.limb_radius_m},
      {s[Joint::kRightHip], s[Joint::kRightFoot], 1.4 * b.limb_radius_m},
  };
}

PersonScriptSpec PaperExperimentScript(const Eigen::Vector2d& lo,
                                       const Eigen::Vector2d& hi, double stand_s) {
  const Eigen::Vector2d c = 0.5 * (lo + hi);
  const double m = 0.4;  // stand points this far inside the area's sides
  PersonScriptSpec spec;
  spec.start_xy = {lo.x() + m, c.y()};
  spec.start_yaw = 0.0;
  using A = PersonAction;
  auto& a = spec.actions;
  a.push_back(A::Stand(stand_s));  // also take-off and the first goal average
  const struct {
    Eigen::Vector2d xy;
    double yaw;
  } sides[] = {{{c.x(), lo.y() + m}, 0.5 * kPi},
               {{hi.x() - m, c.y()}, kPi},
               {{c.x(), hi.y() - m}, -0.5 * kPi}};
  for (const auto& p : sides) {
    a.push_back(A::WalkTo(p.xy));
    a.push_back(A::TurnTo(p.yaw));
    a.push_back(A::Stand(stand_s));
  }
  a.push_back(A::WalkTo(c));
  for (double yaw : {0.5 * kPi, -kPi, 0.5 * kPi, 0.0, 0.5 * kPi}) {
    a.push_back(A::TurnTo(yaw));
    a.push_back(A::Stand(stand_s));
  }
  return spec;
}

double MaxScriptDurationS() {
  // A LogRow, its CSV line (~400 characters) and ~16 metric samples per tick.
  constexpr double kBytesPerTick = sizeof(LogRow) + 400.0 + 16.0 * sizeof(double);
  constexpr double kMaxControlRateHz = 500.0;
  const size_t ticks = BudgetCount(static_cast<size_t>(kBytesPerTick));
  return ticks == SIZE_MAX ? INFINITY : static_cast<double>(ticks) / kMaxControlRateHz;
}

namespace {

using geometry::detail::Map;
using geometry::detail::MapStyle;
using geometry::detail::Source;
using geometry::detail::Value;
using vantage::InputError;

// Unknown keys get a suggestion; a value is reported on its own line (a block
// map's first entry), on its key's only when it has none (null).
constexpr MapStyle kStyle{.suggest_key = true, .value_on_key_line = false};

// The default body scaled to `height_m`; widths and radii of limbs stay.
void ScaleBody(double height_m, BodyDimensions* b) {
  const double scale = height_m / b->height_m;
  b->height_m = height_m;
  b->head_radius_m *= scale;
  b->shoulder_height_m *= scale;
  b->hip_height_m *= scale;
  b->arm_length_m *= scale;
  b->step_length_m *= scale;
}

PersonAction ParseAction(const Value& v) {
  const Map m(v,
              {"walk_to", "speed_mps", "turn_to_deg", "stand_s", "raise_hand", "hold_s"},
              kStyle);
  const int kinds =
      m.Has("walk_to") + m.Has("turn_to_deg") + m.Has("stand_s") + m.Has("raise_hand");
  if (kinds != 1)
    v.Fail("needs exactly one of walk_to, turn_to_deg, stand_s, raise_hand");
  const std::optional<Value> speed = m.Get("speed_mps");
  const std::optional<Value> hold = m.Get("hold_s");
  if (speed && !m.Has("walk_to")) speed->Fail("only with walk_to");
  if (hold && !m.Has("raise_hand")) hold->Fail("only with raise_hand");
  if (const auto w = m.Get("walk_to")) {
    if (!w->node().IsSequence() || w->node().size() != 2) w->FailGot("expected [x, y]");
    const double speed_mps = speed ? speed->Positive() : 0.0;
    const Eigen::Vector2d xy = w->Vec2();
    if (!(xy.cwiseAbs().maxCoeff() <= kMaxCoordinateM))
      w->Fail("must lie within +-" + geometry::detail::Num(kMaxCoordinateM) +
              " m (got [" + geometry::detail::Num(xy.x()) + ", " +
              geometry::detail::Num(xy.y()) + "])");
    return PersonAction::WalkTo(xy, speed_mps);
  }
  if (const auto yaw = m.Get("turn_to_deg"))
    return PersonAction::TurnTo(DegToRad(yaw->Number()));
  if (const auto s = m.Get("stand_s")) return PersonAction::Stand(s->NumberAtLeast(0.0));
  const Value h = m.Need("raise_hand");
  const std::string side = h.node().IsScalar() ? h.node().Scalar() : "";
  if (side != "left" && side != "right") h.FailGot("expected left or right");
  return PersonAction::RaiseHand(side == "left" ? Side::kLeft : Side::kRight,
                                 hold ? hold->NumberAtLeast(0.0) : 1.0);
}

// Refuses a script longer than MaxScriptDurationS(), naming the first action
// whose end passes it (found by bisection over prefixes of the script).
void CheckDuration(const PersonScriptSpec& spec, const std::vector<Value>& actions) {
  const double limit = MaxScriptDurationS();
  auto duration_of = [&](size_t n) {
    PersonScriptSpec prefix = spec;
    prefix.actions.resize(n);
    return PersonScript(prefix).duration_s();
  };
  const double total = duration_of(spec.actions.size());
  if (total <= limit) return;
  size_t lo = 0, hi = spec.actions.size();  // duration_of(lo) <= limit < of(hi)
  while (hi - lo > 1) {
    const size_t mid = lo + (hi - lo) / 2;
    (duration_of(mid) <= limit ? lo : hi) = mid;
  }
  actions[hi - 1].Fail(
      "the script would last " + geometry::detail::Num(total) + " s, over the limit of " +
      geometry::detail::Num(limit) + " s (the memory budget " +
      FormatBytes(static_cast<double>(MemoryBudgetBytes())) +
      " at 500 log rows per simulated second; check stand_s, hold_s, speed_mps and "
      "turn_rate_deg_s)");
}

PersonScriptSpec ParseRoot(const Source& source, const YAML::Node& root) {
  if (!root.IsMap())
    throw InputError(source.file, 1, "script",
                     "expected a mapping (got " + geometry::detail::Describe(root) + ")");
  const Map m(
      Value(&source, root, "", 1),
      {"start", "walk_speed_mps", "turn_rate_deg_s", "arm_raise_s", "body", "actions"},
      kStyle);
  PersonScriptSpec spec;
  const std::optional<Value> start = m.Get("start");
  if (!start) throw InputError(source.file, 1, "start", "missing");
  if (!start->node().IsMap()) start->FailGot("expected {x, y, yaw_deg}");
  const Map xy(*start, {"x", "y", "yaw_deg"}, kStyle);
  if (!xy.Has("x") || !xy.Has("y")) start->Fail("needs x and y");
  spec.start_xy = {xy.Need("x").Number(), xy.Need("y").Number()};
  if (const auto yaw = xy.Get("yaw_deg")) spec.start_yaw = DegToRad(yaw->Number());
  if (const auto v = m.Get("walk_speed_mps")) spec.walk_speed_mps = v->Positive();
  if (const auto v = m.Get("turn_rate_deg_s")) spec.turn_rate = DegToRad(v->Positive());
  if (const auto v = m.Get("arm_raise_s")) spec.arm_raise_s = v->Positive();
  if (const auto body = m.Get("body")) {
    const Map b(*body, {"height_m"}, kStyle);
    if (const auto h = b.Get("height_m")) ScaleBody(h->Positive(), &spec.body);
  }
  if (!(spec.start_xy.cwiseAbs().maxCoeff() <= kMaxCoordinateM))
    start->Fail("x and y must lie within +-" + geometry::detail::Num(kMaxCoordinateM) +
                " m (got " + geometry::detail::Num(spec.start_xy.x()) + ", " +
                geometry::detail::Num(spec.start_xy.y()) + ")");
  std::vector<Value> action_values;
  if (const auto actions = m.Get("actions")) action_values = actions->List();
  for (const Value& a : action_values) spec.actions.push_back(ParseAction(a));
  const std::string problem = spec.validate();
  if (!problem.empty()) throw InputError(source.file, 0, "script", problem);
  CheckDuration(spec, action_values);
  return spec;
}

}  // namespace

PersonScriptSpec ParsePersonScript(const std::string& yaml_text,
                                   const std::string& name_for_messages) {
  const Source source{name_for_messages, ""};
  return ParseRoot(
      source, geometry::detail::LoadYaml(yaml_text, source.file, "yaml: ", "yaml: "));
}

PersonScriptSpec LoadPersonScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw vantage::InputError(path, 0, "file", "cannot be read");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParsePersonScript(buffer.str(), path);
}

}  // namespace vantage::runtime

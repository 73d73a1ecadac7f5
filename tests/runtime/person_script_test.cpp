#include "vantage/runtime/person_script.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "vantage/errors.hpp"

namespace vantage::runtime {
namespace {

using geometry::kPi;
using geometry::WrapAngle;

PersonScriptSpec Simple() {
  PersonScriptSpec s;
  s.start_xy = {0.0, 0.0};
  s.start_yaw = 0.0;
  s.actions = {PersonAction::Stand(1.0), PersonAction::WalkTo({2.0, 0.0}),
               PersonAction::TurnTo(0.5 * kPi), PersonAction::Stand(1.0),
               PersonAction::RaiseHand(Side::kRight, 2.0)};
  return s;
}

TEST(PersonScript, TimelineOfASimpleScript) {
  const PersonScript p(Simple());
  // 1 s stand, 2 s walk at 1 m/s, 1 s turn (90 deg at 90 deg/s), 1 s stand,
  // raise 0.5 + hold 2 + lower 0.5.
  EXPECT_NEAR(p.duration_s(), 1 + 2 + 1 + 1 + 3, 1e-12);
  EXPECT_TRUE(p.StateAt(0.5).floor_xy.isApprox(Eigen::Vector2d(0, 0)));
  const PersonState mid = p.StateAt(2.0);
  EXPECT_NEAR(mid.floor_xy.x(), 1.0, 1e-12);
  EXPECT_NEAR(mid.speed_mps, 1.0, 1e-12);
  EXPECT_NEAR(mid.yaw, 0.0, 1e-12);                    // faces the way it walks
  EXPECT_NEAR(p.StateAt(3.5).yaw, 0.25 * kPi, 1e-12);  // turning in place
  EXPECT_NEAR(p.StateAt(3.5).floor_xy.x(), 2.0, 1e-12);
  EXPECT_NEAR(p.StateAt(100.0).yaw, 0.5 * kPi, 1e-12);  // clamped to the end
}

TEST(PersonScript, HeadIsAboveTheBodyAndTurnsWithIt) {
  const PersonScript p(Simple());
  for (double t : {0.5, 2.0, 3.25, 3.5, 3.75, 4.5}) {
    const PersonState s = p.StateAt(t);
    const BodyDimensions& b = p.spec().body;
    EXPECT_NEAR(s.head_world.z(), b.height_m - b.head_radius_m, 1e-12);
    EXPECT_TRUE(s.head_world.head<2>().isApprox(s.floor_xy));
    // Whole-body turn: shoulders and hips are perpendicular to the facing.
    const Eigen::Vector3d across =
        s.skeleton[Joint::kLeftShoulder] - s.skeleton[Joint::kRightShoulder];
    EXPECT_NEAR(across.norm(), b.shoulder_width_m, 1e-12);
    EXPECT_NEAR(across.x(), -b.shoulder_width_m * std::sin(s.yaw), 1e-12);
    EXPECT_NEAR(across.y(), b.shoulder_width_m * std::cos(s.yaw), 1e-12);
    const Eigen::Vector3d hips =
        s.skeleton[Joint::kLeftHip] - s.skeleton[Joint::kRightHip];
    EXPECT_NEAR(hips.normalized().dot(across.normalized()), 1.0, 1e-12);
  }
}

TEST(PersonScript, LimbsKeepTheirLengthAndSwingWhileWalking) {
  const PersonScript p(Simple());
  const BodyDimensions& b = p.spec().body;
  double max_swing = 0.0;
  for (double t = 1.0; t <= 3.0; t += 0.05) {
    const Skeleton& s = p.StateAt(t).skeleton;
    EXPECT_NEAR((s[Joint::kRightHand] - s[Joint::kRightShoulder]).norm(), b.arm_length_m,
                1e-12);
    max_swing =
        std::max(max_swing, std::abs(s[Joint::kLeftFoot].x() - s[Joint::kLeftHip].x()));
  }
  EXPECT_GT(max_swing, 0.3);  // half a 0.7 m step
  // Standing: feet under the hips.
  const Skeleton& still = p.StateAt(0.5).skeleton;
  EXPECT_NEAR(still[Joint::kLeftFoot].x(), still[Joint::kLeftHip].x(), 1e-12);
}

TEST(PersonScript, RaisedHandCrossesTheGestureHeight) {
  const PersonScript p(Simple());
  auto lift = [&](double t, Joint hand, Joint hip) {
    const Skeleton& s = p.StateAt(t).skeleton;
    return s[hand].z() - s[hip].z();
  };
  EXPECT_LT(lift(4.9, Joint::kRightHand, Joint::kRightHip), 0.0);   // hanging
  EXPECT_GT(lift(6.0, Joint::kRightHand, Joint::kRightHip), 1.0);   // held up
  EXPECT_LT(lift(6.0, Joint::kLeftHand, Joint::kLeftHip), 0.0);     // other hand down
  EXPECT_LT(lift(7.99, Joint::kRightHand, Joint::kRightHip), 0.0);  // lowered again
  // Raised sideways: the hand is outside the right shoulder.
  const PersonState s = p.StateAt(5.25);  // half way up, arm horizontal
  const Eigen::Vector3d out =
      s.skeleton[Joint::kRightHand] - s.skeleton[Joint::kRightShoulder];
  EXPECT_NEAR(out.z(), 0.0, 1e-9);
  const Eigen::Vector2d right(std::sin(s.yaw), -std::cos(s.yaw));
  EXPECT_NEAR(out.head<2>().dot(right), p.spec().body.arm_length_m, 1e-9);
}

TEST(PersonScript, MotionIsContinuous) {
  const PersonScript p(PaperExperimentScript({0.0, 0.0}, {3.5, 3.0}));
  PersonState prev = p.StateAt(0.0);
  for (double t = 0.01; t <= p.duration_s(); t += 0.01) {
    const PersonState s = p.StateAt(t);
    EXPECT_LT((s.head_world - prev.head_world).norm(), 0.0101 + 1e-9) << t;  // <= 1 m/s
    EXPECT_LT(std::abs(WrapAngle(s.yaw - prev.yaw)), 0.5 * kPi * 0.01 + 1e-9) << t;
    prev = s;
  }
}

TEST(PersonScript, PaperExperimentEndsAtTheCentreTurningAsInFig15) {
  const Eigen::Vector2d lo(0.0, 0.0), hi(3.5, 3.0);
  const PersonScript p(PaperExperimentScript(lo, hi));
  const PersonScriptSpec& spec = p.spec();
  // Record the yaw of every stand at the centre.
  std::vector<double> centre_yaws;
  double t = 0.0;
  const PersonScript probe(spec);
  for (t = 0.0; t < p.duration_s(); t += 0.05) {
    const PersonState s = probe.StateAt(t);
    const bool at_centre = (s.floor_xy - 0.5 * (lo + hi)).norm() < 1e-9;
    const PersonState later = probe.StateAt(t + 0.05);
    const bool standing = std::abs(WrapAngle(later.yaw - s.yaw)) < 1e-12 &&
                          (later.floor_xy - s.floor_xy).norm() < 1e-12;
    if (at_centre && standing &&
        (centre_yaws.empty() || std::abs(WrapAngle(s.yaw - centre_yaws.back())) > 0.1))
      centre_yaws.push_back(s.yaw);
  }
  ASSERT_GE(centre_yaws.size(), 5u);
  const std::vector<double> expected = {0.5 * kPi, -kPi, 0.5 * kPi, 0.0, 0.5 * kPi};
  const size_t off = centre_yaws.size() - expected.size();
  for (size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(std::abs(WrapAngle(centre_yaws[off + i] - expected[i])), 0.0, 1e-9) << i;
  EXPECT_NEAR(p.StateAt(p.duration_s()).yaw, 0.5 * kPi, 1e-12);
}

TEST(PersonScript, PaperExperimentHasNineStands) {
  // 1 start + 3 side points + 5 orientations at the centre.
  const double a =
      PersonScript(PaperExperimentScript({0, 0}, {3.5, 3.0}, 4.0)).duration_s();
  const double b =
      PersonScript(PaperExperimentScript({0, 0}, {3.5, 3.0}, 10.0)).duration_s();
  EXPECT_NEAR(b - a, 9 * 6.0, 1e-9);
}

TEST(PersonScript, PaperGoalStaysInsideTheAreaWhileStanding) {
  const Eigen::Vector2d lo(0.0, 0.0), hi(3.5, 3.0);
  const PersonScript p(PaperExperimentScript(lo, hi));
  for (double t = 0.0; t <= p.duration_s(); t += 0.1) {
    const PersonState s = p.StateAt(t);
    if (s.speed_mps > 0.0) continue;
    const PersonState next = p.StateAt(t + 0.1);
    if (std::abs(WrapAngle(next.yaw - s.yaw)) > 1e-12) continue;  // turning
    const Eigen::Vector2d goal =
        s.floor_xy + 1.5 * Eigen::Vector2d(std::cos(s.yaw), std::sin(s.yaw));
    EXPECT_GE(goal.x(), lo.x() - 1e-9) << t;
    EXPECT_LE(goal.x(), hi.x() + 1e-9) << t;
    EXPECT_GE(goal.y(), lo.y() - 1e-9) << t;
    EXPECT_LE(goal.y(), hi.y() + 1e-9) << t;
  }
}

TEST(PersonScript, TurnsTheShorterWay) {
  PersonScriptSpec s;
  s.start_yaw = 0.5 * kPi;
  s.actions = {PersonAction::TurnTo(-kPi)};  // +90 deg through pi, not -270
  const PersonScript p(s);
  EXPECT_NEAR(p.duration_s(), 1.0, 1e-12);
  EXPECT_NEAR(p.StateAt(0.5).yaw, 0.75 * kPi, 1e-12);
}

TEST(PersonScript, BodyPartsForRendering) {
  const PersonScript p(Simple());
  const PersonState s = p.StateAt(0.0);
  const std::vector<Capsule> parts = p.BodyParts(s);
  ASSERT_EQ(parts.size(), 6u);
  EXPECT_TRUE(parts[0].a.isApprox(s.head_world));
  EXPECT_TRUE(parts[0].a.isApprox(parts[0].b));  // sphere
  EXPECT_DOUBLE_EQ(parts[0].radius_m, p.spec().body.head_radius_m);
  // The top of the head is the body height.
  EXPECT_NEAR(parts[0].a.z() + parts[0].radius_m, p.spec().body.height_m, 1e-12);
}

TEST(PersonScript, ParsesAYamlScript) {
  const std::string text = R"(start: {x: 0.5, y: 1.0, yaw_deg: 90}
walk_speed_mps: 0.5
turn_rate_deg_s: 180
body: {height_m: 1.60}
actions:
  - stand_s: 2
  - walk_to: [0.5, 2.0]
  - turn_to_deg: 0
  - raise_hand: left
    hold_s: 1.5
  - walk_to: [1.5, 2.0]
    speed_mps: 1.0
)";
  const PersonScriptSpec spec = ParsePersonScript(text, "walk.yaml");
  EXPECT_TRUE(spec.start_xy.isApprox(Eigen::Vector2d(0.5, 1.0)));
  EXPECT_NEAR(spec.start_yaw, 0.5 * kPi, 1e-12);
  ASSERT_EQ(spec.actions.size(), 5u);
  EXPECT_EQ(spec.actions[3].side, Side::kLeft);
  EXPECT_DOUBLE_EQ(spec.actions[3].duration_s, 1.5);
  EXPECT_DOUBLE_EQ(spec.body.height_m, 1.60);
  const PersonScript p(spec);
  // 2 s stand + 2 s walk (1 m at 0.5) + 0.5 s turn + 2.5 s raise + 1 s walk.
  EXPECT_NEAR(p.duration_s(), 2 + 2 + 0.5 + 2.5 + 1, 1e-12);
  EXPECT_NEAR(p.StateAt(p.duration_s()).head_world.z(), 1.60 - 0.11 * 1.60 / 1.75, 1e-12);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParsePersonScript(text, "bad.yaml");
  } catch (const vantage::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PersonScript, ReportsBadInputWithFileLineAndField) {
  EXPECT_NE(ErrorOf("start: {x: 0, y: 0}\nactions:\n  - jump: 3\n").find("bad.yaml:3"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("start: {x: 0, y: 0}\nactions:\n  - jump: 3\n").find("actions[0].jump"),
      std::string::npos);
  EXPECT_NE(ErrorOf("start: {x: 0, y: 0}\nactions:\n  - raise_hand: up\n")
                .find("left or right"),
            std::string::npos);
  EXPECT_NE(ErrorOf("actions: []\n").find("start"), std::string::npos);
  EXPECT_NE(ErrorOf("start: {x: 0, y: 0}\nwalk_speed_mps: -1\n").find("bad.yaml:2"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start: {x: 0, y: zero}\n").find("start.y"), std::string::npos);
  EXPECT_NE(ErrorOf("start: {x: 0, y: 0}\nactions:\n  - {stand_s: 1, turn_to_deg: 3}\n")
                .find("exactly one"),
            std::string::npos);
}

TEST(PersonScript, SuggestsTheKeyThatWasMeant) {
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nactions:\n  - stnd_s: 3\n"),
            "bad.yaml:3: actions[0].stnd_s: unknown key (got \"stnd_s\", did you mean "
            "\"stand_s\"?)");
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nwalk_sped_mps: 1\n"),
            "bad.yaml:2: walk_sped_mps: unknown key (got \"walk_sped_mps\", did you "
            "mean \"walk_speed_mps\"?)");
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nbody: {height: 1.7}\n"),
            "bad.yaml:2: body.height: unknown key (got \"height\", did you mean "
            "\"height_m\"?)");
  // Nothing close: the allowed keys are listed.
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nactions:\n  - jump: 3\n"),
            "bad.yaml:3: actions[0].jump: unknown key (got \"jump\", expected one of: "
            "walk_to, speed_mps, turn_to_deg, stand_s, raise_hand, hold_s)");
}

TEST(PersonScript, ReportsAnEmptyValueOnItsKeysLine) {
  // An empty value has no position of its own; it is on its key's line, not the
  // next one's.
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nwalk_speed_mps:\nactions: []\n"),
            "bad.yaml:2: walk_speed_mps: expected a number (got nothing)");
  EXPECT_EQ(ErrorOf("start:\nactions: []\n"),
            "bad.yaml:1: start: expected {x, y, yaw_deg} (got nothing)");
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nactions:\n  - raise_hand:\n"),
            "bad.yaml:3: actions[0].raise_hand: expected left or right (got nothing)");
  // A block map's value is reported on its own line.
  EXPECT_EQ(ErrorOf("start:\n  x: 0\n  y: q\n"),
            "bad.yaml:3: start.y: expected a number (got q)");
}

TEST(PersonScript, SaysWhatItGotForAWrongShape) {
  EXPECT_EQ(ErrorOf("- stand_s: 1\n"),
            "bad.yaml:1: script: expected a mapping (got a list of 1 item)");
  EXPECT_EQ(ErrorOf(""), "bad.yaml:1: script: expected a mapping (got nothing)");
  EXPECT_EQ(ErrorOf("start: [0, 0]\n"),
            "bad.yaml:1: start: expected {x, y, yaw_deg} (got a list of 2 items)");
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nwalk_speed_mps: [1]\n"),
            "bad.yaml:2: walk_speed_mps: expected a number (got a list of 1 item)");
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nbody: 1.7\n"),
            "bad.yaml:2: body: expected a map of keys (got 1.7)");
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nactions: {stand_s: 1}\n"),
            "bad.yaml:2: actions: expected a list (got a map)");
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nactions:\n  - stand\n"),
            "bad.yaml:3: actions[0]: expected a map of keys (got stand)");
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nactions:\n  - walk_to: [1, 2, 3]\n"),
            "bad.yaml:3: actions[0].walk_to: expected [x, y] (got a list of 3 items)");
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nactions:\n  - raise_hand: [left]\n"),
            "bad.yaml:3: actions[0].raise_hand: expected left or right (got a list of 1 "
            "item)");
}

TEST(PersonScript, NamesTheBadCoordinate) {
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nactions:\n  - walk_to: [1, b]\n"),
            "bad.yaml:3: actions[0].walk_to[1]: expected a number (got b)");
}

TEST(PersonScript, RejectsDuplicateKeys) {
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nactions:\n  - stand_s: 1\n    stand_s: 2\n"),
            "bad.yaml:4: actions[0].stand_s: duplicate key (first given on line 3)");
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nstart: {x: 1, y: 1}\n"),
            "bad.yaml:2: start: duplicate key (first given on line 1)");
}

TEST(PersonScript, QuotedTextIsNotANumber) {
  EXPECT_EQ(ErrorOf("start: {x: \"1\", y: 0}\n"),
            "bad.yaml:1: start.x: expected a number (got \"1\")");
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\nwalk_speed_mps: .inf\n"),
            "bad.yaml:2: walk_speed_mps: must be a finite number (got .inf)");
}

TEST(PersonScript, ReportsStructuredKeysAsInputErrors) {
  // An InputError, not yaml-cpp's conversion error: the CLI exits 2 only on the former.
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0}\n[1]: 2\n"),
            "bad.yaml:2: keys must be plain names (got a list of 1 item)");
}

TEST(PersonScript, ReportsYamlSyntaxErrorsWithTheirLine) {
  EXPECT_EQ(ErrorOf("start: {x: 0, y: 0\n").rfind("bad.yaml:2: yaml: ", 0), 0u);
}

TEST(PersonScript, LoadsFromAFile) {
  const std::string path = testing::TempDir() + "/vantage_person_script_test.yaml";
  {
    std::ofstream out(path);
    out << "start: {x: 1, y: 2}\nactions:\n  - walk_to: [2, 2]\n";
  }
  const PersonScriptSpec spec = LoadPersonScript(path);
  EXPECT_NEAR(PersonScript(spec).duration_s(), 1.0, 1e-12);
  std::remove(path.c_str());
  EXPECT_THROW(LoadPersonScript(path), vantage::InputError);
}

}  // namespace
// Scripts that would run (nearly) forever or outgrow the memory budget are
// refused at the action that passes the limit, which the message states.
TEST(PersonScript, RefusesScriptsLongerThanTheBudgetAllows) {
  const std::string head = "start: {x: 0.5, y: 1.75}\nactions:\n  - stand_s: 1\n";
  for (const std::string action :
       {"  - stand_s: 1e308\n", "  - raise_hand: right\n    hold_s: 1e308\n",
        "  - walk_to: [2, 0.6]\n    speed_mps: 1e-300\n", "  - stand_s: 1e6\n"}) {
    const std::string e = ErrorOf(head + action);
    EXPECT_EQ(e.rfind("bad.yaml:4: actions[1]: the script would last", 0), 0u) << e;
    EXPECT_NE(e.find("over the limit of"), std::string::npos) << e;
  }
  const std::string turn = ErrorOf(
      "start: {x: 0.5, y: 1.75}\nturn_rate_deg_s: 1e-300\nactions:\n"
      "  - turn_to_deg: 90\n");
  EXPECT_EQ(turn.rfind("bad.yaml:4: actions[0]: the script would last", 0), 0u) << turn;
  EXPECT_NE(turn.find("turn_rate_deg_s"), std::string::npos) << turn;
  // A limit that is not reached: the same script with short stands parses.
  EXPECT_EQ(ErrorOf(head + "  - stand_s: 100\n"), "");
  EXPECT_GT(MaxScriptDurationS(), 3600.0);  // an hour fits any budget above ~1 GiB
}

TEST(PersonScript, RefusesPositionsFarOutsideAnyRoom) {
  const std::string e =
      ErrorOf("start: {x: 0.5, y: 1.75}\nactions:\n  - walk_to: [1e6, 0.6]\n");
  EXPECT_EQ(
      e, "bad.yaml:3: actions[0].walk_to: must lie within +-10000 m (got [1e+06, 0.6])");
  const std::string start = ErrorOf("start: {x: 1e20, y: 1.75}\n");
  EXPECT_EQ(start.rfind("bad.yaml:1: start: x and y must lie within", 0), 0u) << start;
}

}  // namespace vantage::runtime

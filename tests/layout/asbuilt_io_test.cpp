// As-built file reading: every orientation form against analytic rotations,
// frames, round trip, and clear errors with line numbers for malformed files.

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "vantage/errors.hpp"
#include "vantage/geometry/pinhole.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/asbuilt.hpp"

namespace vantage::layout {
namespace {

using geometry::DegToRad;

// The message of the InputError that parsing `text` throws ("" when none).
std::string ErrorOf(const std::string& text) {
  try {
    ParseAsBuilt(text, "ab.yaml");
  } catch (const vantage::InputError& e) {
    return e.what();
  }
  return "";
}

Eigen::Matrix3d Rz(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix();
}

TEST(AsBuiltIo, YawPitchRollIsTheProjectConvention) {
  const AsBuilt a = ParseAsBuilt(R"(cameras:
  - id: cam1
    position: [1, 2, 2.5]
    yaw_pitch_roll_deg: [30, 20, -5]
)",
                                 "ab.yaml");
  ASSERT_EQ(a.cameras.size(), 1u);
  const AsBuiltCamera& c = a.cameras[0];
  EXPECT_EQ(c.id, "cam1");
  EXPECT_EQ(c.line, 2);
  EXPECT_TRUE(c.position.isApprox(Eigen::Vector3d(1, 2, 2.5)));
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(DegToRad(30), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(DegToRad(20), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(DegToRad(-5), Eigen::Vector3d::UnitX()))
          .matrix();
  EXPECT_LT((c.world_R_camera - expected).cwiseAbs().maxCoeff(), 1e-12);
  // Positive pitch looks down: the optical axis has a negative z component.
  EXPECT_LT((c.world_R_camera * Eigen::Vector3d::UnitX()).z(), 0.0);
  const geometry::YawPitchRoll ypr = c.orientation();
  EXPECT_NEAR(ypr.yaw, DegToRad(30), 1e-12);
  EXPECT_NEAR(ypr.pitch, DegToRad(20), 1e-12);
  EXPECT_NEAR(ypr.roll, DegToRad(-5), 1e-12);
}

TEST(AsBuiltIo, QuaternionIsScalarFirstAndNamedFormAgrees) {
  // A 90 deg yaw: w = cos 45, z = sin 45.
  const double h = std::sqrt(0.5);
  const AsBuilt a = ParseAsBuilt(R"(cameras:
  - {id: a, position: [0, 0, 1], quaternion_wxyz: [0.70710678, 0, 0, 0.70710678]}
  - {id: b, position: [0, 0, 1], quaternion: {z: 0.70710678, w: 0.70710678, x: 0, y: 0}}
)",
                                 "ab.yaml");
  ASSERT_EQ(a.cameras.size(), 2u);
  for (const AsBuiltCamera& c : a.cameras) {
    EXPECT_LT((c.world_R_camera - Rz(geometry::kPi / 2)).cwiseAbs().maxCoeff(), 1e-7)
        << c.id;
    EXPECT_NEAR(c.orientation().yaw, geometry::kPi / 2, 1e-7);
  }
  // The same rotation written x, y, z, w (ROS order) but read as w, x, y, z is
  // a different rotation (180 deg about (0, 1, 1)): the order matters.
  const AsBuilt wrong =
      ParseAsBuilt("cameras: [{id: a, position: [0, 0, 1], quaternion_wxyz: [0, 0, " +
                       std::to_string(h) + ", " + std::to_string(h) + "]}]",
                   "ab.yaml");
  EXPECT_GT(
      (wrong.cameras[0].world_R_camera - Rz(geometry::kPi / 2)).cwiseAbs().maxCoeff(),
      0.5);
}

TEST(AsBuiltIo, MatrixFormsAndInverse) {
  // world_T_camera: yaw 90 deg at (1, 2, 3).
  const std::string nested = R"(cameras:
  - id: nested
    world_T_camera:
      - [0, -1, 0, 1]
      - [1,  0, 0, 2]
      - [0,  0, 1, 3]
      - [0,  0, 0, 1]
  - id: flat
    world_T_camera: [0, -1, 0, 1,  1, 0, 0, 2,  0, 0, 1, 3,  0, 0, 0, 1]
  - id: opencv
    world_T_camera: !!opencv-matrix {rows: 4, cols: 4, dt: d,
                                     data: [0, -1, 0, 1, 1, 0, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1]}
  - id: inverse
    # camera_T_world = [R^T | -R^T t]: R^T = Rz(-90), -R^T (1,2,3) = (-2, 1, -3).
    camera_T_world: [[0, 1, 0, -2], [-1, 0, 0, 1], [0, 0, 1, -3], [0, 0, 0, 1]]
  - id: with_position
    position: [1.0004, 2, 3]
    world_T_camera: [0, -1, 0, 1, 1, 0, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1]
)";
  const AsBuilt a = ParseAsBuilt(nested, "ab.yaml");
  ASSERT_EQ(a.cameras.size(), 5u);
  for (const AsBuiltCamera& c : a.cameras) {
    EXPECT_LT((c.world_R_camera - Rz(geometry::kPi / 2)).cwiseAbs().maxCoeff(), 1e-12)
        << c.id;
    EXPECT_LT((c.position - Eigen::Vector3d(1, 2, 3)).norm(), 1e-3) << c.id;
  }
  EXPECT_EQ(a.cameras[4].position.x(), 1.0004);  // `position` wins when both agree
}

TEST(AsBuiltIo, OpticalFrameIsConverted) {
  // A level camera looking along world +x (body = identity): its optical frame
  // has z forward = world x, x right = world -y, y down = world -z; those are
  // the columns of world_R_optical.
  const AsBuilt a = ParseAsBuilt(R"(frame: optical
cameras:
  - id: file_default
    world_T_camera: [[0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, 2], [0, 0, 0, 1]]
  - id: per_camera_body
    frame: body
    world_T_camera: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 2], [0, 0, 0, 1]]
)",
                                 "ab.yaml");
  for (const AsBuiltCamera& c : a.cameras)
    EXPECT_LT((c.world_R_camera - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
              1e-12)
        << c.id;
  // The example of docs/asbuilt-format.md: level, looking along world +y.
  const AsBuilt doc = ParseAsBuilt(R"(cameras:
  - id: cam4
    frame: optical
    world_T_camera:
      - [1,  0, 0, 1.5]
      - [0,  0, 1, 0.0]
      - [0, -1, 0, 2.55]
      - [0,  0, 0, 1]
)",
                                   "doc.yaml");
  EXPECT_LT((doc.cameras[0].world_R_camera - Rz(geometry::kPi / 2)).cwiseAbs().maxCoeff(),
            1e-12);
  // The same with a yawed, pitched camera: world_R_optical = R_body * body_R_optical.
  const Eigen::Matrix3d body = geometry::RotationFromYpr({0.7, 0.3, 0.05});
  const Eigen::Quaterniond q(body * geometry::CameraRotationFromOptical());
  char text[512];
  std::snprintf(text, sizeof text,
                "cameras: [{id: c, frame: optical, position: [0, 0, 2], quaternion_wxyz: "
                "[%.17g, %.17g, %.17g, %.17g]}]",
                q.w(), q.x(), q.y(), q.z());
  const AsBuilt b = ParseAsBuilt(text, "ab.yaml");
  EXPECT_LT((b.cameras[0].world_R_camera - body).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(AsBuiltIo, JsonWithTabsAndRoundTrip) {
  const AsBuilt a = ParseAsBuilt(
      "{\n\t\"cameras\": [\n\t\t{\"id\": \"c1\", \"position\": [1, 2, 3],\n"
      "\t\t \"yaw_pitch_roll_deg\": [10, 20, 1]}\n\t]\n}\n",
      "ab.json");
  ASSERT_EQ(a.cameras.size(), 1u);
  EXPECT_EQ(a.cameras[0].line, 3);
  AsBuilt odd = a;
  odd.cameras[0].id = "7: \"x\" \\ #y";  // YAML-hostile id
  const AsBuilt back = ParseAsBuilt(AsBuiltToYaml(odd, "made by a test"), "back.yaml");
  ASSERT_EQ(back.cameras.size(), 1u);
  EXPECT_EQ(back.cameras[0].id, odd.cameras[0].id);
  EXPECT_LT((back.cameras[0].position - a.cameras[0].position).norm(), 1e-9);
  EXPECT_LT((back.cameras[0].world_R_camera - a.cameras[0].world_R_camera)
                .cwiseAbs()
                .maxCoeff(),
            1e-8);
}

TEST(AsBuiltIo, NearlyOrthonormalMatrixIsRepaired) {
  // Six decimals, as calibration tools print: accepted and made exact.
  const AsBuilt a = ParseAsBuilt(R"(cameras:
  - id: c
    world_T_camera: [[0.707107, -0.707107, 0, 1], [0.707107, 0.707107, 0, 2],
                     [0, 0, 1, 3], [0, 0, 0, 1]]
)",
                                 "ab.yaml");
  const Eigen::Matrix3d& r = a.cameras[0].world_R_camera;
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
            1e-12);
  EXPECT_NEAR(a.cameras[0].orientation().yaw, geometry::kPi / 4, 1e-6);
}

struct BadCase {
  const char* name;
  const char* text;
  const char* expected;  // substring of the message (file:line: field: ...)
};

class AsBuiltErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(AsBuiltErrors, ClearMessage) {
  const BadCase& c = GetParam();
  const std::string message = ErrorOf(c.text);
  EXPECT_NE(message.find(c.expected), std::string::npos)
      << c.name << ": got \"" << message << "\", expected to contain \"" << c.expected
      << "\"";
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, AsBuiltErrors,
    ::testing::Values(
        BadCase{"syntax", "cameras:\n  - id: a\n    position: [1, 2\n", "ab.yaml:"},
        BadCase{"empty", "", "ab.yaml:1: the file is empty"},
        BadCase{"duplicate metadata key",
                "metadata:\n  tool: a\n  stats: {n: 1, n: 2}\n  tool: b\n"
                "cameras: []\n",
                "ab.yaml:3: metadata.stats.n: duplicate key (first given on line 3)"},
        BadCase{"second document",
                "cameras:\n  - {id: a, position: [0, 0, 0], yaw_pitch_roll_deg: [0, 0, "
                "0]}\n---\ncameras: []\n",
                "ab.yaml:3: a second YAML document (after ---)"},
        BadCase{"str tag is text",
                "cameras:\n  - {id: a, position: [!!str 57, 0, 0], yaw_pitch_roll_deg: "
                "[0, 0, 0]}\n",
                "ab.yaml:2: cameras[0].position[0]: expected a number"},
        BadCase{"no cameras", "version: 1\n", "ab.yaml:1: missing key: cameras"},
        BadCase{"empty list", "cameras: []\n", "cameras: expected at least one camera"},
        BadCase{"version", "version: 2\ncameras: []\n",
                "ab.yaml:1: version: unsupported version (got 2, expected 1)"},
        BadCase{"unknown top key", "camera: []\n", "ab.yaml:1: camera: unknown key"},
        BadCase{
            "unknown camera key",
            "cameras:\n  - id: a\n    positon: [1, 2, 3]\n    yaw_pitch_roll_deg: [0, 0, "
            "0]\n",
            "ab.yaml:3: cameras[0].positon: unknown key (expected one of: id, position"},
        BadCase{"missing id",
                "cameras:\n  - position: [1, 2, 3]\n    yaw_pitch_roll_deg: [0, 0, 0]\n",
                "ab.yaml:2: cameras[0]: missing key: id"},
        BadCase{
            "duplicate id",
            "cameras:\n  - {id: a, position: [0, 0, 0], yaw_pitch_roll_deg: [0, 0, 0]}\n"
            "  - {id: a, position: [0, 0, 0], yaw_pitch_roll_deg: [0, 0, 0]}\n",
            "ab.yaml:3: cameras[1].id: duplicate camera id (got \"a\")"},
        BadCase{"duplicate key",
                "cameras:\n  - id: a\n    position: [0, 0, 0]\n    position: [1, 0, 0]\n"
                "    yaw_pitch_roll_deg: [0, 0, 0]\n",
                "ab.yaml:4: cameras[0].position: duplicate key"},
        BadCase{"no orientation", "cameras:\n  - {id: a, position: [0, 0, 0]}\n",
                "ab.yaml:2: cameras[0]: camera 'a' has no orientation"},
        BadCase{"two orientations",
                "cameras:\n  - id: a\n    position: [0, 0, 0]\n    yaw_pitch_roll_deg: "
                "[0, 0, 0]\n"
                "    quaternion_wxyz: [1, 0, 0, 0]\n",
                "camera 'a' has 2 orientations"},
        BadCase{"no position", "cameras:\n  - {id: a, quaternion_wxyz: [1, 0, 0, 0]}\n",
                "ab.yaml:2: cameras[0]: missing key: position"},
        BadCase{"short position",
                "cameras:\n  - id: a\n    position: [0, 0]\n    yaw_pitch_roll_deg: [0, "
                "0, 0]\n",
                "ab.yaml:3: cameras[0].position: expected a list of 3 numbers (got a "
                "list of 2 "
                "items)"},
        BadCase{"not a number",
                "cameras:\n  - id: a\n    position: [0, zero, 0]\n    "
                "yaw_pitch_roll_deg: [0, 0, 0]\n",
                "ab.yaml:3: cameras[0].position[1]: expected a number (got zero)"},
        BadCase{"nan",
                "cameras:\n  - id: a\n    position: [0, .nan, 0]\n    "
                "yaw_pitch_roll_deg: [0, 0, 0]\n",
                "cameras[0].position[1]: must be a finite number"},
        BadCase{"pitch range",
                "cameras:\n  - id: a\n    position: [0, 0, 0]\n    yaw_pitch_roll_deg: "
                "[0, 95, 0]\n",
                "ab.yaml:4: cameras[0].yaw_pitch_roll_deg: pitch must be in [-90, 90] "
                "deg (got 95)"},
        BadCase{"quaternion norm",
                "cameras:\n  - id: a\n    position: [0, 0, 0]\n    quaternion_wxyz: [1, "
                "0, 0, 1]\n",
                "ab.yaml:4: cameras[0].quaternion_wxyz: a rotation quaternion must have "
                "norm 1 "
                "(got norm 1.414213562"},
        BadCase{"quaternion map incomplete",
                "cameras:\n  - id: a\n    position: [0, 0, 0]\n    quaternion: {w: 1, x: "
                "0}\n",
                "cameras[0].quaternion: expected all of w, x, y, z"},
        BadCase{
            "matrix not orthonormal",
            "cameras:\n  - id: a\n    world_T_camera: [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, "
            "0, 0, 0, "
            "0, 1]\n",
            "ab.yaml:3: cameras[0].world_T_camera: the rotation part is not orthonormal"},
        BadCase{"matrix reflection",
                "cameras:\n  - id: a\n    world_T_camera: [-1, 0, 0, 0, 0, 1, 0, 0, 0, "
                "0, 1, 0, 0, "
                "0, 0, 1]\n",
                "the rotation part is a reflection"},
        BadCase{"matrix last row",
                "cameras:\n  - id: a\n    world_T_camera: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, "
                "1, 0, 0, 0, "
                "1, 1]\n",
                "ab.yaml:3: cameras[0].world_T_camera: the last row must be 0 0 0 1 (got "
                "0 0 1 1)"},
        BadCase{"matrix shape",
                "cameras:\n  - id: a\n    world_T_camera: [[1, 0, 0], [0, 1, 0], [0, 0, "
                "1]]\n",
                "expected a 4 x 4 matrix"},
        BadCase{"matrix row length",
                "cameras:\n  - id: a\n    world_T_camera:\n      - [1, 0, 0, 0]\n      - "
                "[0, 1, 0]\n"
                "      - [0, 0, 1, 0]\n      - [0, 0, 0, 1]\n",
                "ab.yaml:5: cameras[0].world_T_camera[1]: expected a list of 4 numbers"},
        BadCase{"position disagrees",
                "cameras:\n  - id: a\n    position: [0.5, 0, 0]\n    world_T_camera: [1, "
                "0, 0, 0, "
                "0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n",
                "ab.yaml:3: cameras[0].position: disagrees with the translation of "
                "cameras[0].world_T_camera by 0.5 m"},
        BadCase{"optical ypr",
                "cameras:\n  - id: a\n    frame: optical\n    position: [0, 0, 0]\n"
                "    yaw_pitch_roll_deg: [0, 0, 0]\n",
                "ab.yaml:3: cameras[0].frame: yaw_pitch_roll_deg is always in the body "
                "frame"},
        BadCase{"bad frame", "frame: camera\ncameras: []\n",
                "ab.yaml:1: frame: expected one of: body, optical (got camera)"}),
    [](const ::testing::TestParamInfo<BadCase>& info) {
      std::string name = info.param.name;
      for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return name;
    });

TEST(AsBuiltIo, LoadReportsMissingFileAndUsesThePathInMessages) {
  EXPECT_THROW(LoadAsBuilt("/nonexistent/asbuilt.yaml"), vantage::InputError);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("asbuilt_io_test_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path)
      << "cameras:\n  - id: a\n    position: [0, 0]\n    yaw_pitch_roll_deg: [0, 0, 0]\n";
  try {
    LoadAsBuilt(path.string());
    ADD_FAILURE() << "no error";
  } catch (const vantage::InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "cameras[0].position");
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace vantage::layout

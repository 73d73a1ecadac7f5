// The HTML view's data: the embedded JSON parsed back with nlohmann, checked
// against independent references: frustum corners against the reduced-FOV
// planes written out here, n per point and each camera's covered points
// against a brute-force FOV test, colours against the heat-map colour map, the
// room against its triangulation, and the page's limits and escaping.

#include "vantage/report/html_export.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "installer_test_scene.hpp"
#include "vantage/coverage/fov.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/report/coverage_map.hpp"
#include "vantage/report/export.hpp"

namespace vantage::report {
namespace {

using geometry::DegToRad;
using nlohmann::json;

// Two cameras on the test rail, overlapping on part of a ROI wider than the
// one camera of PlannedLayout covers, so n takes the values 0, 1 and 2.
struct Fixture {
  geometry::Scene scene = testing::TestScene();
  layout::Layout layout;
  Fixture() {
    scene.roi.boxes[0].min = {0.6, 0.4, 0.8};
    scene.roi.boxes[0].max = {2.8, 2.6, 1.4};
    layout = testing::PlannedLayout(scene);
    layout.cameras.push_back(layout::MakeRailCamera(
        "cam2", scene.rails[0], {1.2, DegToRad(30.0), DegToRad(10.0)}));
  }
};

// R = Rz(yaw) Ry(pitch) Rx(roll) written out (pose.hpp), not RotationFromYpr.
Eigen::Matrix3d Rotation(const geometry::YawPitchRoll& a) {
  const double cy = std::cos(a.yaw), sy = std::sin(a.yaw);
  const double cp = std::cos(a.pitch), sp = std::sin(a.pitch);
  const double cr = std::cos(a.roll), sr = std::sin(a.roll);
  Eigen::Matrix3d z, y, x;
  z << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  y << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  x << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  return z * y * x;
}

// The FOV's boundary rule (coverage/fov.hpp) in double: inside when every plane
// function is >= the tolerance. `margin` is the smallest distance of a plane
// function from the tolerance: points with a tiny margin are ambiguous in float.
bool InsideReducedFov(const geometry::FovLimits& f, const Eigen::Vector3d& p,
                      double* margin) {
  const double eps = coverage::kFovInwardTolerance;
  const double g[4] = {p.x() - f.x_min, f.x_max - p.x(),
                       f.tan_half_h * p.x() - f.margin_y - std::abs(p.y()),
                       f.tan_half_v * p.x() - f.margin_z - std::abs(p.z())};
  bool inside = true;
  *margin = 1e9;
  for (double v : g) {
    inside = inside && v >= eps;
    *margin = std::min(*margin, std::abs(v - eps));
  }
  return inside;
}

Eigen::Vector3d Vec(const json& a) {
  return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()};
}

json ViewData(const Fixture& f) {
  const ViewCoverage coverage = ComputeViewCoverage(f.scene, f.layout, true);
  return json::parse(HtmlViewJson(f.scene, f.layout, coverage));
}

TEST(HtmlView, FrustumCornersLieOnTheReducedFovPlanes) {
  geometry::FovLimits fov;
  fov.x_min = 0.49;
  fov.x_max = 4.37;
  fov.tan_half_h = std::tan(DegToRad(25.0));
  fov.tan_half_v = std::tan(DegToRad(18.0));
  fov.margin_y = fov.margin_z = 0.03;
  const geometry::YawPitchRoll ypr{DegToRad(130.0), DegToRad(22.0), DegToRad(-3.0)};
  const Eigen::Vector3d origin(1.0, -2.0, 2.55);
  const auto corners = FrustumCorners(fov, geometry::MakeWorldTCamera(origin, ypr));
  const Eigen::Matrix3d R = Rotation(ypr);
  // Expected in the camera frame: depth, then the (+y,+z) (-y,+z) (-y,-z) (+y,-z)
  // corners of |y| = tan25 x - 0.03, |z| = tan18 x - 0.03.
  const double depth[2] = {0.49, 4.37};
  const int sy[4] = {1, -1, -1, 1}, sz[4] = {1, 1, -1, -1};
  for (int d = 0; d < 2; ++d)
    for (int c = 0; c < 4; ++c) {
      const double x = depth[d];
      const Eigen::Vector3d p_camera(x, sy[c] * (std::tan(DegToRad(25.0)) * x - 0.03),
                                     sz[c] * (std::tan(DegToRad(18.0)) * x - 0.03));
      const Eigen::Vector3d expected = origin + R * p_camera;
      EXPECT_LT((corners[4 * d + c] - expected).norm(), 1e-12) << d << " " << c;
    }
  // Just inside a corner is in the FOV, just outside is not.
  const Eigen::Vector3d far_corner_camera = R.transpose() * (corners[4] - origin);
  EXPECT_TRUE(fov.Contains(far_corner_camera.x() - 1e-6, far_corner_camera.y() * 0.999,
                           far_corner_camera.z() * 0.999));
  EXPECT_FALSE(fov.Contains(far_corner_camera.x(), far_corner_camera.y() * 1.001,
                            far_corner_camera.z()));
}

TEST(HtmlView, JsonHoldsTheCamerasAndTheirReducedFrusta) {
  const Fixture f;
  const json data = ViewData(f);
  EXPECT_EQ(data.at("format"), "vantage-html-view");
  EXPECT_EQ(data.at("version"), 1);
  EXPECT_EQ(data.at("title"), "installer-test: camera layout");
  const json& cams = data.at("cameras");
  ASSERT_EQ(cams.size(), 2u);
  const geometry::FovLimits fov =
      geometry::DeriveReducedFov(f.scene.camera, f.scene.camera.tolerances);
  for (size_t i = 0; i < 2; ++i) {
    const layout::PlacedCamera& c = f.layout.cameras[i];
    const json& j = cams[i];
    EXPECT_EQ(j.at("id"), c.id);
    EXPECT_EQ(j.at("rail"), "wall");
    EXPECT_NEAR(j.at("s_m").get<double>(), c.rail->state.s, 1e-12);
    EXPECT_LT((Vec(j.at("position")) - c.position).norm(), 1e-6);
    EXPECT_NEAR(j.at("yaw_deg").get<double>(), geometry::RadToDeg(c.orientation.yaw),
                1e-9);
    EXPECT_NEAR(j.at("pitch_deg").get<double>(), geometry::RadToDeg(c.orientation.pitch),
                1e-9);
    const Eigen::Matrix3d R = Rotation(c.orientation);
    for (int a = 0; a < 3; ++a) EXPECT_LT((Vec(j.at("axes")[a]) - R.col(a)).norm(), 1e-5);
    // Each corner, taken back into the camera frame, sits on the planes of the
    // derived reduced FOV: x at the depth limits, |y| and |z| on the side planes.
    ASSERT_EQ(j.at("frustum").size(), 8u);
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p = R.transpose() * (Vec(j.at("frustum")[k]) - c.position);
      EXPECT_NEAR(p.x(), k < 4 ? fov.x_min : fov.x_max, 1e-5) << i << " " << k;
      EXPECT_NEAR(std::abs(p.y()), fov.tan_half_h * p.x() - fov.margin_y, 1e-5);
      EXPECT_NEAR(std::abs(p.z()), fov.tan_half_v * p.x() - fov.margin_z, 1e-5);
      EXPECT_GT(p.y() * (k % 4 == 0 || k % 4 == 3 ? 1 : -1), 0.0);
      EXPECT_GT(p.z() * (k % 4 < 2 ? 1 : -1), 0.0);
    }
  }
  // The reduced FOV the page states is the derived one.
  EXPECT_NEAR(data.at("fov").at("x_max").get<double>(), fov.x_max, 1e-12);
}

TEST(HtmlView, PointCountsAndCoveredPointsMatchABruteForceFovTest) {
  const Fixture f;
  const json data = ViewData(f);
  const json& roi = data.at("roi");
  const size_t count = roi.at("count").get<size_t>();
  ASSERT_EQ(roi.at("xyz").size(), 3 * count);
  ASSERT_EQ(roi.at("n").size(), count);
  const geometry::FovLimits fov =
      geometry::DeriveReducedFov(f.scene.camera, f.scene.camera.tolerances);
  std::vector<std::set<size_t>> covers(2);
  for (size_t c = 0; c < 2; ++c)
    for (const json& run : data.at("cameras")[c].at("covers"))
      for (size_t i = 0; i < run.at(1).get<size_t>(); ++i)
        covers[c].insert(run.at(0).get<size_t>() + i);
  std::map<int, size_t> histogram;
  size_t checked = 0;
  const coverage::RoiSamples samples = coverage::SampleRoi(f.scene);
  ASSERT_EQ(samples.size(), count);
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d p_world = samples.point(i);
    for (int a = 0; a < 3; ++a)  // the page's points: 0.1 mm rounding
      EXPECT_NEAR(roi["xyz"][3 * i + a].get<double>(), p_world[a], 5.1e-5);
    int n = 0;
    bool ambiguous = false;
    for (size_t c = 0; c < 2; ++c) {
      const layout::PlacedCamera& cam = f.layout.cameras[c];
      double margin = 0.0;
      const bool in = InsideReducedFov(
          fov, Rotation(cam.orientation).transpose() * (p_world - cam.position), &margin);
      ambiguous = ambiguous || margin < 1e-5;  // float p_camera: ~1e-6 m
      n += in;
      if (margin >= 1e-5) {
        EXPECT_EQ(covers[c].count(i), in ? 1u : 0u) << c << " " << i;
      }
    }
    if (ambiguous) continue;
    ++checked;
    EXPECT_EQ(roi["n"][i].get<int>(), n) << i;
    ++histogram[n];
  }
  EXPECT_GT(checked, count * 9 / 10);
  EXPECT_GT(histogram[0], 0u);  // the test sees every outcome
  EXPECT_GT(histogram[1], 0u);
  EXPECT_GT(histogram[2], 0u);
  for (size_t c = 0; c < 2; ++c)
    EXPECT_EQ(data["cameras"][c].at("covered_points").get<size_t>(), covers[c].size());
  EXPECT_EQ(data.at("summary").at("uncovered").get<size_t>(),
            static_cast<size_t>(std::count(roi["n"].begin(), roi["n"].end(), 0)));
}

TEST(HtmlView, ColoursAreTheCoverageMapColours) {
  const Fixture f;
  const json data = ViewData(f);
  const json& colours = data.at("colours");
  ASSERT_EQ(colours.size(), 3u);  // n = 0, 1, 2 (k = 1, n_max = 2)
  for (int n = 0; n < 3; ++n) {
    const Eigen::Vector3d rgb = HeatMapColour(n, 1, 2);
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", int(std::lround(rgb.x() * 255)),
                  int(std::lround(rgb.y() * 255)), int(std::lround(rgb.z() * 255)));
    EXPECT_EQ(colours[n].at("n"), n);
    EXPECT_EQ(colours[n].at("rgb"), hex);
  }
  EXPECT_EQ(colours[0].at("rgb"), "#d6171c");  // red: not covered
  EXPECT_NE(colours[1].at("rgb"), colours[2].at("rgb"));
}

TEST(HtmlView, RoomIsTheOccluderTriangulation) {
  Fixture f;
  geometry::Box box;
  box.center = {1.5, 1.5, 0.5};
  box.half_extents = {0.2, 0.3, 0.5};
  box.yaw = DegToRad(20.0);
  f.scene.room.boxes.push_back(box);
  geometry::ExtrudedPolygon prism;
  prism.xy = {{0, 2}, {0.5, 2}, {0.5, 2.5}, {0.25, 2.8}, {0, 2.5}};
  prism.z_max = 1.8;
  f.scene.room.prisms.push_back(prism);
  geometry::TriangleMesh table;  // a mesh, as loaded from a file
  table.vertices = {{2.0f, 0.5f, 0.7f}, {2.4f, 0.5f, 0.7f}, {2.4f, 0.9f, 0.75f}};
  table.triangles = {{0, 1, 2}};
  f.scene.room.meshes.push_back(table);
  const json data = ViewData(f);
  const geometry::TriangleMesh mesh = f.scene.room.Triangulate();
  ASSERT_EQ(mesh.num_triangles(), 12u + 16u + 1u);  // box, 5-gon prism, mesh
  const json& room = data.at("room");
  ASSERT_EQ(room.at("triangles").size(), 3 * mesh.num_triangles());
  ASSERT_EQ(room.at("vertices").size(), 3 * mesh.vertices.size());
  for (size_t t = 0; t < mesh.num_triangles(); ++t)
    for (int a = 0; a < 3; ++a) {
      const int v = room["triangles"][3 * t + a].get<int>();
      EXPECT_EQ(v, mesh.triangles[t][a]);
      for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(room["vertices"][3 * v + d].get<double>(), mesh.vertices[v][d], 6e-5);
    }
  EXPECT_TRUE(data.at("summary").at("occlusion").get<bool>() == false);  // scene: off
}

TEST(HtmlView, WithoutCoverageThePointsHaveNoCounts) {
  const Fixture f;
  const ViewCoverage none = PointsWithoutCoverage(f.scene);
  const json data = json::parse(HtmlViewJson(f.scene, f.layout, none));
  EXPECT_TRUE(data.at("roi").at("n").is_null());
  EXPECT_TRUE(data.at("colours").empty());
  EXPECT_TRUE(data.at("cameras")[0].at("covers").is_null());
  EXPECT_EQ(data.at("roi").at("count").get<size_t>(), none.roi.size());
}

TEST(HtmlView, RefusesInputsPastTheLimits) {
  Fixture f;
  while (f.layout.cameras.size() <= kMaxHtmlCameras)
    f.layout.cameras.push_back(f.layout.cameras[0]);
  const ViewCoverage none = PointsWithoutCoverage(f.scene);
  try {
    HtmlViewJson(f.scene, f.layout, none);
    FAIL() << "no error";
  } catch (const vantage::InputError& e) {
    EXPECT_EQ(e.field(), "cameras");
    EXPECT_EQ(e.file(), "layout");
    EXPECT_NE(std::string(e.what()).find("at most 2000 cameras (got 2001)"),
              std::string::npos)
        << e.what();
  }
  // Too many points: named by the ROI step that makes them.
  Fixture big;
  big.scene.roi.boxes[0].min = {0.0, 0.0, 0.0};
  big.scene.roi.boxes[0].max = {32.0, 32.0, 2.0};  // 321 x 321 x 21 = 2 163 861
  try {
    HtmlViewJson(big.scene, big.layout, PointsWithoutCoverage(big.scene));
    FAIL() << "no error";
  } catch (const vantage::InputError& e) {
    EXPECT_EQ(e.field(), "roi.step");
    EXPECT_NE(std::string(e.what()).find("at most 2000000 ROI points (got 2163861)"),
              std::string::npos)
        << e.what();
  }
  // Mismatched coverage is a programming error.
  const Fixture two;
  ViewCoverage bad = ComputeViewCoverage(two.scene, two.layout, false);
  bad.n.pop_back();
  EXPECT_THROW(HtmlViewJson(two.scene, two.layout, bad), std::invalid_argument);
}

TEST(HtmlView, PageEmbedsTheDataAndEscapesScriptEnds) {
  if (!HtmlViewAvailable()) GTEST_SKIP() << "built without libjs-three";
  Fixture f;
  f.scene.name = "lab </script><b>x</b>";
  const ViewCoverage coverage = ComputeViewCoverage(f.scene, f.layout, true);
  const std::string page = RenderHtmlView(f.scene, f.layout, coverage);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("THREE.OrbitControls"), std::string::npos);  // inlined, not linked
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_EQ(page.find("</script><b>"), std::string::npos);
  EXPECT_NE(page.find("<title>lab &lt;/script&gt;&lt;b&gt;x&lt;/b&gt;: camera layout"),
            std::string::npos);
  const json data = json::parse(ExtractHtmlViewJson(page));
  EXPECT_EQ(data.at("scene"), f.scene.name);
  EXPECT_EQ(data.at("cameras").size(), 2u);
  EXPECT_EQ(ExtractHtmlViewJson("<html></html>"), "");
}

TEST(HtmlView, ExportLayoutWritesTheHtmlFile) {
  if (!HtmlViewAvailable()) GTEST_SKIP() << "built without libjs-three";
  EXPECT_EQ(ParseExportFormat("HTML"), ExportFormat::kHtml);
  EXPECT_EQ(ParseExportFormat("htm"), ExportFormat::kHtml);
  EXPECT_STREQ(ToString(ExportFormat::kHtml), "html");
  const Fixture f;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "html_export_test_view.html";
  ExportOptions options;
  options.layout_name = "plan.json";
  ExportLayout(f.scene, f.layout, ExportFormat::kHtml, path.string(), options);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(path);
  const json data = json::parse(ExtractHtmlViewJson(text.str()));
  EXPECT_EQ(data.at("layout"), "plan.json");
  EXPECT_EQ(data.at("roi").at("n").size(), data.at("roi").at("count").get<size_t>());
}

}  // namespace
}  // namespace vantage::report

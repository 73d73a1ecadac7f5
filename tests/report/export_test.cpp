// Installer exports: mounting quantities against analytic values, the CSV read
// back, the JSON round trip, the footprint polygon against a brute-force FOV
// test, the plan scale, and the SVG/PDF rendered to pixels (pdftoppm) to see
// that pages are drawn and that the colour map follows the coverage.

#include "vantage/report/export.hpp"

#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "installer_test_scene.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/layout_io.hpp"
#include "vantage/report/coverage_map.hpp"

namespace vantage::report {
namespace {

using namespace vantage::layout;  // the layout data every module exchanges

using geometry::DegToRad;
using geometry::RadToDeg;
using testing::PlannedLayout;
using testing::TestScene;
namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() / ("export_test_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// A layout of three rail cameras with varied states, one with a CSV-hostile id.
Layout ThreeCameras(const geometry::Scene& scene) {
  Layout layout;
  layout.scene = scene.source_path;
  const geometry::Rail& rail = scene.rails[0];
  layout.cameras.push_back(MakeRailCamera("a", rail, {1.2, DegToRad(30), DegToRad(10)}));
  layout.cameras.push_back(
      MakeRailCamera("b,\"2\"", rail, {2.6, DegToRad(25), DegToRad(-5)}));
  layout.cameras.push_back(MakeRailCamera("c", rail, {3.5, DegToRad(40), DegToRad(-20)}));
  return layout;
}

TEST(Export, ParseFormat) {
  EXPECT_EQ(ParseExportFormat("csv"), ExportFormat::kCsv);
  EXPECT_EQ(ParseExportFormat("SVG"), ExportFormat::kSvg);
  EXPECT_EQ(ParseExportFormat("Pdf"), ExportFormat::kPdf);
  EXPECT_EQ(ParseExportFormat("json"), ExportFormat::kJson);
  EXPECT_FALSE(ParseExportFormat("png").has_value());
  EXPECT_FALSE(ParseExportFormat("").has_value());
  for (ExportFormat f :
       {ExportFormat::kCsv, ExportFormat::kSvg, ExportFormat::kPdf, ExportFormat::kJson})
    EXPECT_EQ(ParseExportFormat(ToString(f)), f);
}

TEST(Export, MountingOnAnEdge) {
  const geometry::Scene scene = TestScene();
  const Layout layout = ThreeCameras(scene);
  const MountingInstructions m = ComputeMounting(scene, layout.cameras[0]);
  EXPECT_EQ(m.camera_id, "a");
  EXPECT_EQ(m.rail_id, "wall");
  EXPECT_DOUBLE_EQ(m.s_m, 1.2);
  EXPECT_EQ(m.nearest_vertex, 0);  // 1.2 m from V0, 1.8 m from V1
  EXPECT_NEAR(m.from_nearest_vertex_m, 1.2, 1e-12);
  EXPECT_TRUE(m.towards_end);
  EXPECT_TRUE(m.nearest_vertex_world.isApprox(Eigen::Vector3d(0, 0, 2.5)));
  EXPECT_NEAR(m.height_m, 2.5, 1e-12);
  EXPECT_TRUE(m.position_world.isApprox(Eigen::Vector3d(1.2, 0, 2.5)));
  // Edge V0 -> V1 runs along +x with the room on the left: the normal is +y.
  EXPECT_NEAR(m.wall_normal_yaw_rad, DegToRad(90), 1e-12);
  EXPECT_NEAR(m.yaw_from_normal_rad, DegToRad(10), 1e-12);
  EXPECT_NEAR(m.yaw_world_rad, DegToRad(100), 1e-12);
  EXPECT_NEAR(m.pitch_rad, DegToRad(30), 1e-12);
  // The axis drops 2.5 m over 2.5 / tan(30 deg) = 4.330 m along yaw 100 deg;
  // that is beyond the room (y <= 3), so the wall mark comes first.
  ASSERT_TRUE(m.floor_target_world.has_value());
  const double d = 2.5 / std::tan(DegToRad(30));
  EXPECT_NEAR(m.floor_target_distance_m, d, 1e-9);
  EXPECT_TRUE(
      m.floor_target_world->isApprox(Eigen::Vector3d(1.2 + d * std::cos(DegToRad(100)),
                                                     d * std::sin(DegToRad(100)), 0.0),
                                     1e-12));
  ASSERT_TRUE(m.wall_target_world.has_value());
  const double t_horizontal = 3.0 / std::sin(DegToRad(100));  // to the wall y = 3
  EXPECT_NEAR(m.wall_target_world->y(), 3.0, 1e-9);
  EXPECT_NEAR(m.wall_target_world->x(), 1.2 + t_horizontal * std::cos(DegToRad(100)),
              1e-9);
  EXPECT_NEAR(m.wall_target_world->z(), 2.5 - t_horizontal * std::tan(DegToRad(30)),
              1e-9);
  EXPECT_DOUBLE_EQ(m.tolerances.translation_m, 0.03);
}

TEST(Export, MountingNearCornersAndOnClosedRails) {
  const geometry::Scene scene = TestScene();
  const Layout layout = ThreeCameras(scene);
  const MountingInstructions before =
      ComputeMounting(scene, layout.cameras[1]);  // s = 2.6
  EXPECT_EQ(before.nearest_vertex, 1);
  EXPECT_NEAR(before.from_nearest_vertex_m, 0.4, 1e-12);
  EXPECT_FALSE(before.towards_end);
  const MountingInstructions after =
      ComputeMounting(scene, layout.cameras[2]);  // s = 3.5
  EXPECT_EQ(after.nearest_vertex, 1);
  EXPECT_NEAR(after.from_nearest_vertex_m, 0.5, 1e-12);
  EXPECT_TRUE(after.towards_end);
  // On the second edge (along +y, room to its left = -x) the normal is 180 deg.
  EXPECT_NEAR(after.wall_normal_yaw_rad, DegToRad(180), 1e-12);
  // A floor target inside the room: no wall mark.
  EXPECT_FALSE(after.wall_target_world.has_value());
  ASSERT_TRUE(after.floor_target_world.has_value());
  EXPECT_NEAR(after.floor_target_distance_m, 2.5 / std::tan(DegToRad(40)), 1e-9);

  // A closed square rail: s = 15.5 of 16 m is 0.5 m before V0, the short way.
  geometry::Scene square = scene;
  square.rails.clear();
  square.rails.emplace_back(
      "loop", std::vector<Eigen::Vector3d>{{0, 0, 2}, {4, 0, 2}, {4, 4, 2}, {0, 4, 2}},
      true, geometry::InwardSide::kLeft);
  const PlacedCamera c = MakeRailCamera("q", square.rails[0], {15.5, DegToRad(20), 0});
  const MountingInstructions q = ComputeMounting(square, c);
  EXPECT_EQ(q.nearest_vertex, 0);
  EXPECT_NEAR(q.from_nearest_vertex_m, 0.5, 1e-12);
  EXPECT_FALSE(q.towards_end);
  EXPECT_TRUE(q.position_world.isApprox(Eigen::Vector3d(0, 0.5, 2)));

  // Looking up: no floor target.
  PlacedCamera up = layout.cameras[0];
  up.orientation.pitch = DegToRad(-10);
  EXPECT_FALSE(ComputeMounting(scene, up).floor_target_world.has_value());
  // A free camera has no rail fields.
  PlacedCamera free = layout.cameras[0];
  free.rail.reset();
  const MountingInstructions f = ComputeMounting(scene, free);
  EXPECT_TRUE(f.rail_id.empty());
  EXPECT_EQ(f.nearest_vertex, -1);
}

TEST(Export, CsvReadsBackToThePoses) {
  const geometry::Scene scene = TestScene();
  const Layout layout = ThreeCameras(scene);
  std::istringstream csv(ExportCsv(scene, layout));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> header = SplitCsvLine(line);
  auto col = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return size_t{0};
  };
  size_t rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> f = SplitCsvLine(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    const PlacedCamera& cam = layout.cameras[rows];
    EXPECT_EQ(f[col("id")], cam.id);
    EXPECT_EQ(f[col("rail_id")], "wall");
    const double s = std::stod(f[col("s_m")]);
    EXPECT_NEAR(s, cam.rail->state.s, 5e-5);
    // The position and yaw follow from the rail columns alone.
    const geometry::Rail& rail = scene.rails[0];
    const Eigen::Vector3d p(std::stod(f[col("x_m")]), std::stod(f[col("y_m")]),
                            std::stod(f[col("z_m")]));
    EXPECT_LT((p - rail.PositionAt(s)).norm(), 2e-4);
    EXPECT_LT((p - cam.position).norm(), 1e-4);
    EXPECT_NEAR(std::stod(f[col("height_m")]), cam.position.z(), 5e-5);
    const double yaw = std::stod(f[col("yaw_world_deg")]);
    const double from_normal = std::stod(f[col("yaw_from_normal_deg")]);
    const double normal = std::stod(f[col("wall_normal_yaw_deg")]);
    EXPECT_NEAR(RadToDeg(geometry::WrapAngle(DegToRad(normal + from_normal - yaw))), 0.0,
                2e-3);
    EXPECT_NEAR(RadToDeg(geometry::WrapAngle(DegToRad(yaw) - cam.orientation.yaw)), 0.0,
                1e-3);
    EXPECT_NEAR(std::stod(f[col("pitch_deg")]), RadToDeg(cam.orientation.pitch), 1e-3);
    EXPECT_NEAR(std::stod(f[col("roll_deg")]), 0.0, 1e-3);
    // The distance from the nearest corner agrees with s.
    const int v = std::stoi(f[col("nearest_vertex")].substr(1));
    const double from_vertex = std::stod(f[col("from_vertex_m")]);
    EXPECT_NEAR(rail.cumulative_lengths()[v] + from_vertex, s, 2e-4);
    EXPECT_NEAR(std::stod(f[col("tol_yaw_pitch_deg")]), 2.0, 1e-9);
    EXPECT_NEAR(std::stod(f[col("tol_roll_deg")]), 3.0, 1e-9);
    EXPECT_NEAR(std::stod(f[col("tol_position_m")]), 0.03, 1e-9);
    ++rows;
  }
  EXPECT_EQ(rows, layout.cameras.size());
}

// A wall-patch camera: the mounting record and the CSV name the surface and its
// (u, v); the yaw is split into the patch's reference (its normal) and the
// offset from it; the rail columns stay empty.
TEST(Export, SurfaceCamerasStateTheSurfaceAndTheirCoordinates) {
  geometry::Scene scene = TestScene();
  // The wall y = 3 seen from the room (-y side): +x is to the right, so the
  // corners run counter-clockwise from (0, 3, 1.5) towards +x; it looks -y.
  scene.surfaces.push_back(geometry::Surface::Patch(
      "north", {{0, 3, 1.5}, {3, 3, 1.5}, {3, 3, 2.7}, {0, 3, 2.7}}, 0.0, 0.5));
  Layout layout = PlannedLayout(scene);
  layout.cameras.push_back(MakeSurfaceCamera("n1", scene.surfaces[0],
                                             {1.25, 0.5, DegToRad(30), DegToRad(20)}));
  const MountingInstructions m = ComputeMounting(scene, layout.cameras[1]);
  EXPECT_TRUE(m.rail_id.empty());
  EXPECT_EQ(m.surface_id, "north");
  EXPECT_DOUBLE_EQ(m.surface_u_m, 1.25);
  EXPECT_DOUBLE_EQ(m.surface_v_m, 0.5);
  EXPECT_TRUE(m.position_world.isApprox(Eigen::Vector3d(1.25, 3.0, 2.0), 1e-12));
  EXPECT_NEAR(m.wall_normal_yaw_rad, DegToRad(-90), 1e-12);
  EXPECT_NEAR(m.yaw_from_normal_rad, DegToRad(20), 1e-12);
  EXPECT_NEAR(m.yaw_world_rad, DegToRad(-70), 1e-12);
  // The plan extent holds the patch.
  EXPECT_GE(PlanExtent(scene).max().y(), 3.0);

  std::istringstream csv(ExportCsv(scene, layout));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> header = SplitCsvLine(line);
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<size_t>(it - header.begin());
  };
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(SplitCsvLine(line)[col("surface_id")], "");  // the rail camera
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> f = SplitCsvLine(line);
  ASSERT_EQ(f.size(), header.size());
  EXPECT_EQ(f[col("rail_id")], "");
  EXPECT_EQ(f[col("s_m")], "");
  EXPECT_EQ(f[col("surface_id")], "north");
  EXPECT_EQ(f[col("surface_u_m")], "1.2500");
  EXPECT_EQ(f[col("surface_v_m")], "0.5000");
  EXPECT_NEAR(std::stod(f[col("yaw_from_normal_deg")]), 20.0, 1e-3);
  EXPECT_NEAR(std::stod(f[col("wall_normal_yaw_deg")]), -90.0, 1e-3);
}

TEST(Export, JsonRoundTripGivesIdenticalPoses) {
  const geometry::Scene scene = TestScene();
  Layout layout = ThreeCameras(scene);
  layout.cameras[1].orientation.roll = DegToRad(0.37);  // hand-tuned, off the rail model
  layout.cameras[1].rail.reset();
  TempDir dir;
  const std::string path = dir / "layout.json";
  ExportLayout(scene, layout, ExportFormat::kJson, path);
  const Layout back = LoadLayout(path, &scene);
  ASSERT_EQ(back.cameras.size(), layout.cameras.size());
  for (size_t i = 0; i < layout.cameras.size(); ++i) {
    EXPECT_EQ(back.cameras[i].id, layout.cameras[i].id);
    const geometry::Pose a = layout.cameras[i].world_T_camera();
    const geometry::Pose b = back.cameras[i].world_T_camera();
    EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-12) << i;
    EXPECT_EQ(back.cameras[i].rail.has_value(), layout.cameras[i].rail.has_value());
  }
}

// Point-in-convex-polygon (CCW), with the distance to the nearest edge.
double InsideDistance(const std::vector<Eigen::Vector2d>& poly,
                      const Eigen::Vector2d& q) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = (b - a).normalized();
    d = std::min(d, e.x() * (q - a).y() - e.y() * (q - a).x());  // > 0 left of a->b
  }
  return d;
}

TEST(Export, FootprintMatchesTheFovTest) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pitch(DegToRad(10), DegToRad(60)),
      yaw(-geometry::kPi, geometry::kPi), roll(DegToRad(-5), DegToRad(5)),
      height(0.0, 2.0);
  geometry::CameraModel model;
  model.tolerances = {DegToRad(2), DegToRad(1), 0.03};
  for (const geometry::FovLimits& fov : {model.FullFov(), model.ReducedFov()})
    for (int trial = 0; trial < 12; ++trial) {
      const geometry::Pose pose =
          geometry::MakeWorldTCamera({1.0, 2.0, 2.5}, {yaw(rng), pitch(rng), roll(rng)});
      const double h = height(rng);
      const std::vector<Eigen::Vector2d> poly = FovFootprint(fov, pose, h);
      ASSERT_GE(poly.size(), 3u) << trial;
      double area = 0.0;
      for (size_t i = 0; i < poly.size(); ++i)
        area += poly[i].x() * poly[(i + 1) % poly.size()].y() -
                poly[(i + 1) % poly.size()].x() * poly[i].y();
      EXPECT_GT(area, 0.0) << "not counter-clockwise";
      int inside = 0;
      for (double x = -4.0; x <= 6.0; x += 0.05)
        for (double y = -3.0; y <= 7.0; y += 0.05) {
          const Eigen::Vector2d q(x, y);
          const double d = InsideDistance(poly, q);
          if (std::abs(d) < 1e-6) continue;  // on an edge: either answer is right
          const Eigen::Vector3d p = pose.inverse() * Eigen::Vector3d(x, y, h);
          EXPECT_EQ(d > 0, fov.Contains(p.x(), p.y(), p.z())) << x << " " << y;
          inside += d > 0;
        }
      EXPECT_GT(inside, 0);
    }
  // A plane above a camera looking down misses the frustum.
  const geometry::Pose down =
      geometry::MakeWorldTCamera({0, 0, 2.5}, {0, DegToRad(80), 0});
  EXPECT_TRUE(FovFootprint(model.FullFov(), down, 4.0).empty());
}

TEST(Export, PlanScaleIsTheSmallestRoundScaleThatFits) {
  // 3.6 x 4.1 m in 189 x 144 mm needs 1:28.5 -> 1:50.
  EXPECT_EQ(PlanScaleDenominator(3.6, 4.1, 189, 144), 50.0);
  EXPECT_EQ(PlanScaleDenominator(3.0, 3.0, 150, 150), 20.0);  // exactly 1:20
  EXPECT_EQ(PlanScaleDenominator(3.0, 3.0, 149, 149), 25.0);
  EXPECT_EQ(PlanScaleDenominator(30.0, 10.0, 200, 200), 200.0);  // 1:150 -> 1:200
  EXPECT_EQ(PlanScaleDenominator(0.5, 0.5, 200, 200), 10.0);
  EXPECT_EQ(PlanScaleDenominator(70.0, 10.0, 200, 200), 500.0);  // 1:350 -> 1:500
  EXPECT_EQ(PlanScaleDenominator(14.0, 10.0, 200, 200), 75.0);   // 1:70 -> 1:75
}

TEST(Export, OptionsAreValidated) {
  ExportOptions options;
  EXPECT_EQ(options.validate(), "");
  options.footprint_heights_m = {0.5, 1.0, 1.5, 2.0};
  EXPECT_NE(options.validate(), "");
  options.footprint_heights_m = {std::nan("")};
  EXPECT_NE(options.validate(), "");
  const geometry::Scene scene = TestScene();
  EXPECT_THROW(RenderPlanSvg(scene, PlannedLayout(scene), {}, options),
               std::invalid_argument);
}

TEST(Export, SvgIsAnA4OrA3PageInPoints) {
  const geometry::Scene scene = TestScene();
  const Layout layout = PlannedLayout(scene);
  const PlanCoverage cov = ComputePlanCoverage(scene, layout, true);
  EXPECT_EQ(cov.uncovered, 0u);
  const std::string a4 = RenderPlanSvg(scene, layout, cov);
  EXPECT_EQ(a4.rfind("<?xml", 0), 0u);
  EXPECT_NE(a4.find("<svg"), std::string::npos);
  // 297 x 210 mm = 841.89 x 595.28 pt, with units so it prints to scale.
  auto size = [](const std::string& svg, const std::string& attr) {
    const std::string head = svg.substr(0, 600);  // the <svg ...> element
    std::smatch m;
    if (!std::regex_search(head, m, std::regex(attr + "=\"([0-9.]+)pt\""))) return -1.0;
    return std::stod(m[1].str());
  };
  EXPECT_NEAR(size(a4, "width"), 297.0 / 25.4 * 72.0, 0.01) << a4.substr(0, 300);
  EXPECT_NEAR(size(a4, "height"), 210.0 / 25.4 * 72.0, 0.01);
  ExportOptions a3;
  a3.paper = PaperSize::kA3;
  const std::string big = RenderPlanSvg(scene, layout, cov, a3);
  EXPECT_NEAR(size(big, "width"), 420.0 / 25.4 * 72.0, 0.01);
  EXPECT_NEAR(size(big, "height"), 297.0 / 25.4 * 72.0, 0.01);
}

bool HavePdftoppm() { return std::system("command -v pdftoppm >/dev/null 2>&1") == 0; }

// Fraction of pixels that are not (near) white, and of pixels near `rgb`.
struct PixelStats {
  double non_white = 0.0;
  double near_colour = 0.0;
  int width = 0, height = 0;
};

PixelStats Stats(const std::string& png, const Eigen::Vector3d& rgb) {
  PixelStats s;
  cairo_surface_t* img = cairo_image_surface_create_from_png(png.c_str());
  if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(img);
    ADD_FAILURE() << "cannot read " << png;
    return s;
  }
  cairo_surface_flush(img);
  s.width = cairo_image_surface_get_width(img);
  s.height = cairo_image_surface_get_height(img);
  const int stride = cairo_image_surface_get_stride(img);
  const unsigned char* data = cairo_image_surface_get_data(img);
  size_t non_white = 0, near = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const uint32_t px = *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x);
      const double r = ((px >> 16) & 0xff) / 255.0, g = ((px >> 8) & 0xff) / 255.0,
                   b = (px & 0xff) / 255.0;
      non_white += (r < 0.94 || g < 0.94 || b < 0.94);
      near += std::abs(r - rgb.x()) < 0.06 && std::abs(g - rgb.y()) < 0.06 &&
              std::abs(b - rgb.z()) < 0.06;
    }
  cairo_surface_destroy(img);
  const double n = static_cast<double>(s.width) * s.height;
  s.non_white = non_white / n;
  s.near_colour = near / n;
  return s;
}

TEST(Export, PdfPackRendersPlanAndOneSheetPerCamera) {
  if (!HavePdftoppm()) GTEST_SKIP() << "pdftoppm (poppler-utils) is not installed";
  const geometry::Scene scene = TestScene();
  Layout layout = PlannedLayout(scene);
  layout.cameras.push_back(
      MakeRailCamera("cam2", scene.rails[0], {1.0, DegToRad(30), 0}));
  TempDir dir;
  const std::string pdf = dir / "pack.pdf";
  ExportLayout(scene, layout, ExportFormat::kPdf, pdf);
  ASSERT_EQ(ReadFile(pdf).rfind("%PDF-", 0), 0u);
  const std::string cmd = "pdftoppm -r 40 -png " + pdf + " " + (dir / "page");
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::vector<std::string> pages;
  for (const auto& e : fs::directory_iterator(dir.path()))
    if (e.path().extension() == ".png") pages.push_back(e.path().string());
  std::sort(pages.begin(), pages.end());
  ASSERT_EQ(pages.size(), 3u);  // the plan and one sheet per camera
  const Eigen::Vector3d red = HeatMapColour(0, 1, 2);
  const PixelStats plan = Stats(pages[0], red);
  EXPECT_GT(plan.width, plan.height);  // landscape
  EXPECT_GT(plan.non_white, 0.08) << "the plan page looks blank";
  // Everything is covered: no red cells beyond the legend's swatch.
  EXPECT_LT(plan.near_colour, 0.003);
  for (size_t p = 1; p < pages.size(); ++p) {
    const PixelStats sheet = Stats(pages[p], red);
    EXPECT_LT(sheet.width, sheet.height);  // portrait
    EXPECT_GT(sheet.non_white, 0.04) << "sheet " << p << " looks blank";
  }
}

TEST(Export, ColourMapShowsUncoveredPoints) {
  if (!HavePdftoppm()) GTEST_SKIP() << "pdftoppm (poppler-utils) is not installed";
  const geometry::Scene scene = TestScene();
  Layout layout = PlannedLayout(scene);
  layout.cameras[0].orientation.yaw += geometry::kPi;  // looking at the wall
  layout.cameras[0].rail.reset();
  TempDir dir;
  const std::string pdf = dir / "pack.pdf";
  ExportLayout(scene, layout, ExportFormat::kPdf, pdf);
  const std::string cmd = "pdftoppm -r 40 -png -f 1 -l 1 " + pdf + " " + (dir / "page");
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::string page;
  for (const auto& e : fs::directory_iterator(dir.path()))
    if (e.path().extension() == ".png") page = e.path().string();
  const PixelStats plan = Stats(page, HeatMapColour(0, 1, 1));
  // The ROI is 1.2 x 1.2 m, at 1:25 about 48 x 48 mm of the 297 x 210 mm page.
  EXPECT_GT(plan.near_colour, 0.02);
}

TEST(Export, WritesAtomicallyAndReportsUnwritablePaths) {
  const geometry::Scene scene = TestScene();
  const Layout layout = PlannedLayout(scene);
  TempDir dir;
  const std::string path = dir / "cams.csv";
  std::ofstream(path) << "old content that is longer than nothing";
  ExportLayout(scene, layout, ExportFormat::kCsv, path);
  EXPECT_EQ(ReadFile(path), ExportCsv(scene, layout));
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1u);  // no temp file left behind
  EXPECT_THROW(
      ExportLayout(scene, layout, ExportFormat::kSvg, "/nonexistent-dir/plan.svg"),
      vantage::InputError);
  EXPECT_FALSE(fs::exists("/nonexistent-dir/plan.svg"));
}

}  // namespace
}  // namespace vantage::report

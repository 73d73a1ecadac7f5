#include "vantage/report/coverage_map.hpp"

#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <string>

#include "../coverage/test_scenes.hpp"
#include "vantage/coverage/roi.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/report/evaluate.hpp"

namespace vantage::report {
namespace {

using namespace vantage::layout;  // the layout data every module exchanges

using coverage::testing::PaperReducedFov;
using geometry::DegToRad;

// A 3 m long, 0.3 m wide strip (31 x 4 columns, 3 heights).
geometry::Scene StripScene() {
  geometry::Scene scene;
  scene.name = "strip";
  scene.source_path = "strip.yaml";
  scene.camera.explicit_reduced = PaperReducedFov();
  scene.requirements.occlusion = false;
  scene.roi.step_m = 0.1;
  geometry::RoiBox box;
  box.min = {0.0, 1.6, 1.0};
  box.max = {3.0, 1.9, 1.2};
  scene.roi.boxes.push_back(box);
  return scene;
}

// One camera 2 m before the strip looking along +x: it sees x <= 2.37 (depth
// limit 4.37 m), so the left part is covered and the right part is not.
Layout HalfLayout() {
  Layout layout;
  PlacedCamera c;
  c.id = "west";
  c.position = {-2.0, 1.75, 1.1};
  c.orientation = {0.0, 0.0, 0.0};
  layout.cameras.push_back(c);
  return layout;
}

struct Rgb {
  int r, g, b;
};

class Png {
 public:
  explicit Png(const std::string& path)
      : surface_(cairo_image_surface_create_from_png(path.c_str())) {}
  ~Png() { cairo_surface_destroy(surface_); }
  bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  Rgb at(const Eigen::Vector2d& uv) const {
    const int u = static_cast<int>(std::floor(uv.x())),
              v = static_cast<int>(std::floor(uv.y()));
    const unsigned char* row = cairo_image_surface_get_data(surface_) +
                               v * cairo_image_surface_get_stride(surface_);
    uint32_t px;
    std::memcpy(&px, row + 4 * u, 4);  // ARGB32, native endian, opaque here
    return {static_cast<int>((px >> 16) & 255), static_cast<int>((px >> 8) & 255),
            static_cast<int>(px & 255)};
  }

 private:
  cairo_surface_t* surface_;
};

bool IsRed(const Rgb& c) { return c.r > 180 && c.g < 70 && c.b < 70; }

bool Matches(const Rgb& c, const Eigen::Vector3d& expected) {
  return std::abs(c.r - expected.x() * 255) <= 2 &&
         std::abs(c.g - expected.y() * 255) <= 2 &&
         std::abs(c.b - expected.z() * 255) <= 2;
}

std::filesystem::path TempDir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(CoverageMap, MinOverHeightsMatchesBruteForce) {
  geometry::Scene scene = StripScene();
  scene.roi.boxes[0].max.z() = 1.6;  // 7 heights
  geometry::Box hole;                // removes the whole column at x = 1.0, y = 1.7
  hole.center = {1.0, 1.7, 1.3};
  hole.half_extents = {0.04, 0.04, 1.0};
  scene.roi.exclusions.push_back(hole);
  const coverage::RoiSamples roi = coverage::SampleRoi(scene);
  ASSERT_TRUE(roi.is_grid());
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> dist(0, 9);
  std::vector<uint16_t> n(roi.size());
  for (auto& v : n) v = static_cast<uint16_t>(dist(rng));

  const ColumnMap map = MinOverHeights(roi, n);
  EXPECT_EQ(map.nx, 31);
  EXPECT_EQ(map.ny, 4);
  // Reference: group points by rounded xy.
  std::map<std::pair<long, long>, int> expected;
  for (size_t p = 0; p < roi.size(); ++p) {
    const auto key =
        std::pair{std::lround(roi.x[p] * 1000), std::lround(roi.y[p] * 1000)};
    auto [it, fresh] = expected.emplace(key, n[p]);
    if (!fresh) it->second = std::min<int>(it->second, n[p]);
  }
  int holes = 0;
  for (int j = 0; j < map.ny; ++j)
    for (int i = 0; i < map.nx; ++i) {
      const Eigen::Vector2d c = map.center(i, j);
      const auto key = std::pair{std::lround(c.x() * 1000), std::lround(c.y() * 1000)};
      const auto it = expected.find(key);
      if (it == expected.end()) {
        EXPECT_EQ(map.at(i, j), -1);
        ++holes;
      } else {
        EXPECT_EQ(map.at(i, j), it->second) << i << "," << j;
      }
    }
  EXPECT_EQ(holes, 1);
  EXPECT_THROW(MinOverHeights(roi, std::vector<uint16_t>(3)), std::invalid_argument);
  EXPECT_THROW(MinOverHeights(coverage::MakeSamples({{0, 0, 0}}), {0}),
               std::invalid_argument);
}

TEST(CoverageMap, ColoursSeparateUncoveredFromCovered) {
  EXPECT_EQ(HeatMapColour(0, 1, 5), HeatMapColour(0, 3, 3));
  const Eigen::Vector3d red = HeatMapColour(0, 1, 5);
  EXPECT_GT(red.x(), 0.7);
  EXPECT_LT(red.y(), 0.2);
  // Below k: one colour, neither red nor on the ramp.
  EXPECT_EQ(HeatMapColour(1, 3, 6), HeatMapColour(2, 3, 6));
  EXPECT_NE(HeatMapColour(1, 3, 6), red);
  // The ramp: distinct, never reddish, darker with n.
  for (int v = 3; v <= 8; ++v) {
    const Eigen::Vector3d c = HeatMapColour(v, 3, 8);
    EXPECT_FALSE(c.x() > 0.6 && c.y() < 0.4) << v;
    if (v > 3) {
      EXPECT_LT(c.sum(), HeatMapColour(v - 1, 3, 8).sum()) << v;
    }
  }
}

TEST(CoverageMap, PngShowsTheUncoveredHalfInRed) {
  const geometry::Scene scene = StripScene();
  const Layout layout = HalfLayout();
  EvaluateOptions options;
  options.threads = 1;
  const Evaluation eval = EvaluateLayout(scene, layout, options);

  // Brute-force n per column with the exact FOV (no grid point lies on a face here).
  const geometry::FovLimits fov = PaperReducedFov();
  const geometry::Pose camera_T_world = layout.cameras[0].world_T_camera().inverse();
  std::map<std::pair<long, long>, int> column_min;
  for (size_t p = 0; p < eval.roi.size(); ++p) {
    const Eigen::Vector3d q = camera_T_world * eval.roi.point(p);
    const int n = fov.Contains(q.x(), q.y(), q.z()) ? 1 : 0;
    const auto key =
        std::pair{std::lround(eval.roi.x[p] * 10), std::lround(eval.roi.y[p] * 10)};
    auto [it, fresh] = column_min.emplace(key, n);
    if (!fresh) it->second = std::min(it->second, n);
  }
  int covered = 0, uncovered = 0;
  for (const auto& [key, n] : column_min) (n ? covered : uncovered)++;
  ASSERT_EQ(covered, 24 * 4);   // x = 0.0 .. 2.3
  ASSERT_EQ(uncovered, 7 * 4);  // x = 2.4 .. 3.0

  const auto dir = TempDir("vantage_heat_map");
  const std::string path = (dir / "map.png").string();
  HeatMapOptions map_options;
  map_options.title = "strip";
  MapFrame frame;
  const std::string bytes = RenderHeatMap(ImageFormat::kPng, scene, eval.roi,
                                          eval.report.n, layout, map_options, &frame);
  WriteHeatMap(path, scene, eval.roi, eval.report.n, layout, map_options);
  const Png png(path);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), frame.width_px);
  EXPECT_EQ(png.height(), frame.height_px);
  EXPECT_EQ(std::filesystem::file_size(path), bytes.size());

  // Interior columns (the ROI outline runs through the boundary ones).
  int checked = 0;
  for (const auto& [key, n] : column_min) {
    const Eigen::Vector2d xy(key.first / 10.0, key.second / 10.0);
    if (key.first == 0 || key.first == 30 || key.second == 16 || key.second == 19)
      continue;
    const Rgb c = png.at(frame.Pixel(xy));
    if (n == 0) {
      EXPECT_TRUE(IsRed(c)) << xy.transpose() << " " << c.r << "," << c.g << "," << c.b;
    } else {
      EXPECT_FALSE(IsRed(c)) << xy.transpose();
      EXPECT_TRUE(Matches(c, HeatMapColour(1, 1, 1))) << xy.transpose();
    }
    ++checked;
  }
  EXPECT_EQ(checked, 29 * 2);
  // Outside the ROI (but inside the plot) the background stays white.
  const Rgb outside = png.at(frame.Pixel({1.5, 1.35}));
  EXPECT_EQ(outside.r + outside.g + outside.b, 3 * 255);
  std::filesystem::remove_all(dir);
}

TEST(CoverageMap, EveryCountGetsItsColour) {
  // Synthetic n: column i has min n = i % 5 (one height gets it, others more).
  const geometry::Scene scene = StripScene();
  const coverage::RoiSamples roi = coverage::SampleRoi(scene);
  std::vector<uint16_t> n(roi.size());
  for (size_t p = 0; p < roi.size(); ++p)
    n[p] = static_cast<uint16_t>(roi.ijk[p].x() % 5 + (roi.ijk[p].z() == 1 ? 0 : 2));
  HeatMapOptions options;
  options.k = 2;
  // Two cameras off the strip, the second looking straight down (no arrow): no
  // stray strokes may join them across the cells.
  Layout layout;
  PlacedCamera a, b;
  a.id = "side";
  a.position = {-0.5, 1.0, 2.0};
  b.id = "down";
  b.position = {3.5, 2.5, 2.0};
  b.orientation.pitch = DegToRad(90.0);
  layout.cameras = {a, b};
  MapFrame frame;
  const auto dir = TempDir("vantage_heat_map_counts");
  const std::string path = (dir / "counts.png").string();
  WriteHeatMap(path, scene, roi, n, layout, options);
  RenderHeatMap(ImageFormat::kPng, scene, roi, n, layout, options, &frame);
  const Png png(path);
  ASSERT_TRUE(png.ok());
  const int n_max = 4 + 2;  // the scale tops at the largest n
  // Every pixel of the interior cells (rows y = 1.7 and 1.8; the outline runs
  // through the boundary cells' centres).
  int bad = 0;
  for (int i = 1; i < 30; ++i)
    for (double y : {1.7, 1.8})
      for (int du = -6; du <= 6; ++du)
        for (int dv = -6; dv <= 6; ++dv) {
          const Rgb c = png.at(frame.Pixel({0.1 * i, y}) + Eigen::Vector2d(du, dv));
          if (!Matches(c, HeatMapColour(i % 5, 2, n_max)) && ++bad <= 5)
            ADD_FAILURE() << "column " << i << " y " << y << " (" << du << "," << dv
                          << "): " << c.r << "," << c.g << "," << c.b;
        }
  EXPECT_EQ(bad, 0);
  std::filesystem::remove_all(dir);
}

TEST(CoverageMap, MeshesInTheRoiHeightsAreShaded) {
  geometry::Scene scene = StripScene();
  // A "table top" at 1.1 m over x in [0.5, 1.5] (inside the ROI's 1.0-1.2 m) and a
  // floor triangle at z = 0 under everything (below the ROI: not drawn).
  geometry::TriangleMesh table;
  table.vertices = {
      {0.5f, 1.0f, 1.1f}, {1.5f, 1.0f, 1.1f}, {1.5f, 2.5f, 1.1f}, {0.5f, 2.5f, 1.1f}};
  table.triangles = {{0, 1, 2}, {0, 2, 3}};
  geometry::TriangleMesh floor;
  floor.vertices = {{-5.0f, -5.0f, 0.0f}, {10.0f, -5.0f, 0.0f}, {0.0f, 10.0f, 0.0f}};
  floor.triangles = {{0, 1, 2}};
  scene.room.meshes = {table, floor};
  const coverage::RoiSamples roi = coverage::SampleRoi(scene);
  const std::vector<uint16_t> n(roi.size(), 1);
  const auto dir = TempDir("vantage_heat_map_mesh");
  const std::string path = (dir / "mesh.png").string();
  MapFrame frame;
  WriteHeatMap(path, scene, roi, n, Layout{}, {});
  RenderHeatMap(ImageFormat::kPng, scene, roi, n, Layout{}, {}, &frame);
  const Png png(path);
  ASSERT_TRUE(png.ok());
  const Eigen::Vector3d cell = HeatMapColour(1, 1, 1);
  const Eigen::Vector3d shaded = 0.55 * Eigen::Vector3d::Constant(0.45) + 0.45 * cell;
  EXPECT_TRUE(Matches(png.at(frame.Pixel({1.0, 1.7})), shaded));  // under the table
  EXPECT_TRUE(Matches(png.at(frame.Pixel({2.5, 1.7})), cell));    // only the floor
  const Rgb outside = png.at(frame.Pixel({2.5, 1.3}));            // floor, no ROI
  EXPECT_EQ(outside.r + outside.g + outside.b, 3 * 255);
  std::filesystem::remove_all(dir);
}

TEST(CoverageMap, FormatsByExtension) {
  EXPECT_EQ(ImageFormatForPath("a/b.PNG"), ImageFormat::kPng);
  EXPECT_EQ(ImageFormatForPath("b.svg"), ImageFormat::kSvg);
  EXPECT_EQ(ImageFormatForPath("b.pdf"), ImageFormat::kPdf);
  EXPECT_EQ(ImageFormatForPath("b.jpg"), std::nullopt);
  EXPECT_EQ(ImageFormatForPath("png"), std::nullopt);

  const geometry::Scene scene = StripScene();
  const coverage::RoiSamples roi = coverage::SampleRoi(scene);
  const std::vector<uint16_t> n(roi.size(), 1);
  const std::string svg = RenderHeatMap(ImageFormat::kSvg, scene, roi, n, HalfLayout());
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  const std::string pdf = RenderHeatMap(ImageFormat::kPdf, scene, roi, n, HalfLayout());
  EXPECT_EQ(pdf.rfind("%PDF", 0), 0u);

  const auto dir = TempDir("vantage_heat_map_ext");
  const std::string bad = (dir / "map.jpg").string();
  EXPECT_THROW(WriteHeatMap(bad, scene, roi, n, HalfLayout()), vantage::InputError);
  EXPECT_FALSE(std::filesystem::exists(bad));
  HeatMapOptions wrong;
  wrong.k = 0;
  EXPECT_FALSE(wrong.validate().empty());
  EXPECT_THROW(RenderHeatMap(ImageFormat::kPng, scene, roi, n, HalfLayout(), wrong),
               std::invalid_argument);
  EXPECT_THROW(RenderHeatMap(ImageFormat::kPng, scene, roi, {1, 2}, HalfLayout()),
               std::invalid_argument);
  HeatMapOptions short_uncertain;
  short_uncertain.uncertain = {1, 0};  // one value per point, or none
  EXPECT_THROW(
      RenderHeatMap(ImageFormat::kPng, scene, roi, n, HalfLayout(), short_uncertain),
      std::invalid_argument);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vantage::report

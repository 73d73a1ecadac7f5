#pragma once
// Installer exports of a layout (format notes: docs/layout-format.md, "Exports"):
//   csv  one row per camera: rail, distances, height, pose, tolerances;
//   svg  a to-scale top-view plan (A4/A3 landscape) with rails, distance marks,
//        camera footprints, the coverage colour map and the ROI boundary;
//   pdf  the installer pack: page 1 the plan, then one mounting sheet per camera;
//   json the layout file itself (layout_io.hpp), the machine format;
//   html a self-contained 3-D view to orbit and click (html_export.hpp).
// SVG and PDF come from one cairo drawing code path. Units: the structs below are
// metres and radians (world frame); files print metres and degrees.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/coverage/roi.hpp"
#include "vantage/geometry/camera_model.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/layout/layout.hpp"

namespace vantage::report {

enum class ExportFormat { kCsv, kSvg, kPdf, kJson, kHtml };

// "csv", "svg", "pdf", "json", "html" or "htm" (case-insensitive) -> format;
// nullopt otherwise.
std::optional<ExportFormat> ParseExportFormat(std::string_view name);
const char* ToString(ExportFormat format);

// What an installer needs to mount one camera, derived from the plan.
struct MountingInstructions {
  std::string camera_id;
  std::string rail_id;  // empty: a free-standing camera (no rail fields below)
  double s_m = 0.0;     // arc length along the rail from its first vertex (V0)
  // The rail vertex (corner) nearest along the rail, and the distance from it
  // along the rail (>= 0); `towards_end` tells whether the camera lies on the
  // side of increasing s from that vertex.
  int nearest_vertex =
      -1;  // index into Rail::vertices() (closed rails: never the repeat)
  Eigen::Vector3d nearest_vertex_world = Eigen::Vector3d::Zero();
  double from_nearest_vertex_m = 0.0;
  bool towards_end = true;
  // A surface camera (rail_id empty): the surface and the camera's 2-D surface
  // coordinates (geometry/surface.hpp: a ceiling's are world x and y).
  std::string surface_id;  // empty: not on a surface
  double surface_u_m = 0.0;
  double surface_v_m = 0.0;
  // World yaw of the wall's inward normal (or the corner bisector) at s, the
  // reference the layout's yaw offset is measured from (a surface: its
  // reference yaw).
  double wall_normal_yaw_rad = 0.0;

  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();
  double height_m = 0.0;  // position z (floor at z = 0)
  double yaw_world_rad = 0.0;
  double yaw_from_normal_rad = 0.0;  // CCW positive; free cameras: 0
  double pitch_rad = 0.0;            // positive looks down
  double roll_rad = 0.0;
  // Where the optical axis hits the floor z = 0 (only when it points down and
  // the camera is above the floor), and its horizontal distance from the wall
  // foot (the point on the floor below the camera).
  std::optional<Eigen::Vector3d> floor_target_world;
  double floor_target_distance_m = 0.0;
  // Where the optical axis leaves the scene's plan extent (the xy bounding box
  // of rails, room solids and ROI: the walls of a rectangular room) when that
  // comes before the floor: a mark on the far wall to aim at instead.
  std::optional<Eigen::Vector3d> wall_target_world;

  geometry::Tolerances tolerances;  // the ones the layout was planned for
};

// Preconditions: a rail camera's rail exists in `scene` (LoadLayout with the
// scene checks this). const inputs => thread-safe.
MountingInstructions ComputeMounting(const geometry::Scene& scene,
                                     const layout::PlacedCamera& camera);

// The xy bounding box of the scene's rails, surfaces, room solids and ROI (no
// cameras):
// the walls of a rectangular room. Empty box when the scene has none of them.
Eigen::AlignedBox2d PlanExtent(const geometry::Scene& scene);

enum class PaperSize { kA4, kA3 };

struct ExportOptions {
  PaperSize paper = PaperSize::kA4;  // landscape; the plan is drawn to a round scale
  // Heights (m, world z) of the reduced-FOV footprints drawn for each camera;
  // empty = the ROI's lowest and highest sample heights. At most 3 values.
  std::vector<double> footprint_heights_m;
  // Colour map of the coverage count (min n over heights per column, reduced
  // FOV, as coverage_map.hpp). Needs a grid ROI; off = no coverage computation.
  bool coverage_map = true;
  bool occlusion = true;         // and scene.requirements.occlusion, for the colour map
  std::string title;             // empty = "<scene name>: camera layout"
  std::string layout_name;       // html: the layout file named on the page
  std::string validate() const;  // empty = OK
};

// The drawings' limits (docs/resources.md): every camera gets a label placed
// against the others, and the PDF a mounting sheet whose location map shows all
// of them, so their cost grows with the square of the count. Larger layouts:
// the CSV (linear) or split rooms.
inline constexpr size_t kMaxSvgCameras = 2000;
inline constexpr size_t kMaxPdfCameras = 100;

// The CSV text (header + one row per camera, '.' decimals, RFC 4180 quoting).
std::string ExportCsv(const geometry::Scene& scene, const layout::Layout& layout);

// The coverage count per ROI point, handed to the drawing code so callers that
// already have it (or tests) need not recompute. Empty n = no colour map.
struct PlanCoverage {
  coverage::RoiSamples roi;  // SampleRoi(scene)
  std::vector<uint16_t> n;   // n(P) per point of roi (reduced FOV); empty = none
  size_t uncovered = 0;      // points with n < k
  int k = 1;                 // scene.requirements.k
  bool occlusion = false;    // whether occlusion was tested
};

// n(P) of `layout` over SampleRoi(scene) with the reduced FOV; occlusion when
// `occlusion` and the scene asks for it. Throws vantage::InputError (ROI).
PlanCoverage ComputePlanCoverage(const geometry::Scene& scene,
                                 const layout::Layout& layout, bool occlusion);

// SVG plan / PDF installer pack as file bytes. Throws std::invalid_argument when
// options.validate() fails.
std::string RenderPlanSvg(const geometry::Scene& scene, const layout::Layout& layout,
                          const PlanCoverage& coverage,
                          const ExportOptions& options = {});
std::string RenderInstallerPdf(const geometry::Scene& scene, const layout::Layout& layout,
                               const PlanCoverage& coverage,
                               const ExportOptions& options = {});

// Renders `format` and writes it to `path` atomically (temp file + rename);
// computes the coverage for svg/pdf/html when options.coverage_map. Throws
// vantage::InputError when the file cannot be written or the ROI is invalid,
// std::invalid_argument for invalid options.
void ExportLayout(const geometry::Scene& scene, const layout::Layout& layout,
                  ExportFormat format, const std::string& path,
                  const ExportOptions& options = {});

// The plan's scale denominator (1:N) for a drawing area of `width_mm` x
// `height_mm` holding `extent_x_m` x `extent_y_m`: the smallest of the round
// scales 1:10, 1:20, 1:25, 1:50, 1:75, 1:100, 1:200, 1:250, 1:500, 1:1000, ...
// that fits. Exposed for tests.
double PlanScaleDenominator(double extent_x_m, double extent_y_m, double width_mm,
                            double height_mm);

// The reduced-FOV footprint: the convex polygon (world xy, CCW) where the
// frustum `fov` of `world_T_camera` cuts the plane z = height; empty when it
// does not. Exposed for tests.
std::vector<Eigen::Vector2d> FovFootprint(const geometry::FovLimits& fov,
                                          const geometry::Pose& world_T_camera,
                                          double height_m);

}  // namespace vantage::report

#pragma once
// The 3-D view of a layout (`vantage export --format html`, docs/html-view.md):
// one self-contained HTML page, three.js (Debian libjs-three, embedded in the
// library at build time) and the view's own script inlined, the data embedded
// as JSON in <script type="application/json" id="vantage-data">. No network or
// file is needed to open it.
//
// The page draws every solid the scene occludes with (scene.room.Triangulate():
// one triangle soup, so any kind of room geometry the scene gains is drawn as
// the occlusion test sees it), the rails, the ROI points coloured by their
// coverage count n (HeatMapColour, the `check --map` colours), and each camera
// as a small body with its reduced-FOV frustum (FrustumCorners). Clicking a
// camera shows its id, rail, position, yaw/pitch and the points it covers.
// Units: world frame, metres in the JSON; angles in degrees there, as in files.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/coverage/bitset.hpp"
#include "vantage/coverage/roi.hpp"
#include "vantage/geometry/camera_model.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/layout/layout.hpp"

namespace vantage::report {

// Whether this build embeds three.js (libjs-three found at configure time).
// Without it RenderHtmlView and ExportLayout(kHtml) throw vantage::InputError.
bool HtmlViewAvailable();

// The page's limits (docs/resources.md): the browser holds every point,
// triangle and camera in memory and draws them each frame.
inline constexpr size_t kMaxHtmlPoints = 2'000'000;
inline constexpr size_t kMaxHtmlTriangles = 2'000'000;
inline constexpr size_t kMaxHtmlCameras = 2000;

struct HtmlViewOptions {
  std::string title;  // empty = "<scene name>: camera layout"
  // The layout file's name as shown on the page (informative); empty = none.
  std::string layout_name;
  std::string validate() const;  // empty = OK
};

// Coverage of each camera over the ROI, as the page shows it.
struct ViewCoverage {
  coverage::RoiSamples roi;               // SampleRoi(scene)
  std::vector<coverage::Bitset> visible;  // per layout camera, over roi; may be empty
  std::vector<uint16_t> n;                // n(P) per roi point; empty = not computed
  int k = 1;                              // scene.requirements.k (>= 1)
  bool occlusion = false;                 // whether rays were cast
};

// The same engine as `vantage check` (coverage::MakeEngine, reduced FOV):
// occlusion when `occlusion` and the scene asks for it and has a room.
// Throws vantage::InputError (bad ROI).
ViewCoverage ComputeViewCoverage(const geometry::Scene& scene,
                                 const layout::Layout& layout, bool occlusion);
// The ROI points alone (no n, no visible sets: grey points on the page).
ViewCoverage PointsWithoutCoverage(const geometry::Scene& scene);

// The reduced-FOV frustum of a camera as 8 world points: the near face
// (camera x = fov.x_min) then the far face (x = fov.x_max), each in the order
// (+y, +z), (-y, +z), (-y, -z), (+y, -z) of the camera frame (y left, z up):
// |y| = tan_half_h x - margin_y, |z| = tan_half_v x - margin_z (FovLimits).
std::array<Eigen::Vector3d, 8> FrustumCorners(const geometry::FovLimits& fov,
                                              const geometry::Pose& world_T_camera);

// The embedded data (keys in docs/html-view.md) as JSON text. Throws
// vantage::InputError(layout/scene, 0, field, ...) past the limits above and
// std::invalid_argument when options.validate() fails or coverage does not
// match (n and visible sized for roi and layout, or empty).
std::string HtmlViewJson(const geometry::Scene& scene, const layout::Layout& layout,
                         const ViewCoverage& coverage,
                         const HtmlViewOptions& options = {});

// The whole page: HtmlViewJson inlined with three.js and the view script.
// Throws as HtmlViewJson, and vantage::InputError when !HtmlViewAvailable().
std::string RenderHtmlView(const geometry::Scene& scene, const layout::Layout& layout,
                           const ViewCoverage& coverage,
                           const HtmlViewOptions& options = {});

// The JSON text embedded in a page made by RenderHtmlView (the inverse of the
// embedding); empty when the page holds none. For tests and tools.
std::string ExtractHtmlViewJson(const std::string& html);

}  // namespace vantage::report

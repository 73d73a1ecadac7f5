#pragma once
// Top-view coverage heat maps: n(P) reduced to one value per xy column (the
// minimum over heights, so a column is as good as its worst point), drawn with
// the ROI outline, room solids, rails, cameras, a legend, axes and a scale bar.
// Rendered with cairo to PNG, SVG or PDF, chosen by the file extension.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/roi.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/layout/layout.hpp"

namespace vantage::report {

// min n over heights per xy column of a grid ROI (world frame, m).
struct ColumnMap {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // centre of column (0, 0)
  double step_m = 0.0;
  int nx = 0;
  int ny = 0;
  std::vector<int> min_n;  // nx * ny, index j * nx + i; -1 = no ROI point there

  int at(int i, int j) const { return min_n[static_cast<size_t>(j) * nx + i]; }
  Eigen::Vector2d center(int i, int j) const {
    return origin + step_m * Eigen::Vector2d(i, j);
  }
};

// Preconditions: roi.is_grid(), n.size() == roi.size() (throws
// std::invalid_argument otherwise). Columns span the ROI's xy index range.
ColumnMap MinOverHeights(const coverage::RoiSamples& roi, const std::vector<uint16_t>& n);

enum class ImageFormat { kPng, kSvg, kPdf };

// By the extension, case-insensitive: .png, .svg, .pdf; nullopt otherwise.
std::optional<ImageFormat> ImageFormatForPath(const std::string& path);

struct HeatMapOptions {
  double pixels_per_metre = 150.0;  // PNG pixels (SVG/PDF points) per metre; > 0
  int k = 1;          // required coverage: 0 < n < k is drawn as "below k"; >= 1
  int n_max = 0;      // top of the colour scale; 0 = the largest n in the map
  std::string title;  // first line of the caption; empty = none
  std::string
      subtitle;  // under the title (e.g. the numbers), '\n' between lines; empty = none
  bool draw_room = true;  // room boxes and prisms; mesh triangles within the ROI's
                          // height range as a footprint
  bool draw_rails = true;
  // Per ROI point, 1 = its cell is uncertain (coverage/volume.hpp: the sample is
  // covered, no camera certifies the whole cell); columns holding one are
  // crossed out in purple. Empty = no volume overlay; else one value per point.
  std::vector<uint8_t> uncertain;
  std::string validate() const;  // empty = OK
};

// Where the world lies in a rendered picture (pixels for PNG, points for SVG/PDF;
// origin top-left, v down). Lets callers overlay or probe the map.
struct MapFrame {
  double pixels_per_metre = 0.0;  // may be below the option for very large maps
  double left_px = 0.0;           // canvas u of world x = x_min
  double top_px = 0.0;            // canvas v of world y = y_max
  double x_min = 0.0;             // world extent of the plot, m
  double y_max = 0.0;
  int width_px = 0;  // whole canvas
  int height_px = 0;
  Eigen::Vector2d Pixel(const Eigen::Vector2d& p_world) const {
    return {left_px + (p_world.x() - x_min) * pixels_per_metre,
            top_px + (y_max - p_world.y()) * pixels_per_metre};
  }
};

// The picture as file bytes. Points of a non-grid ROI are drawn as dots. The
// colour of n: 0 red; 0 < n < k orange; n >= k a light-green-to-dark-blue ramp
// up to n_max (HeatMapColour). Throws std::invalid_argument when
// options.validate() fails or n.size() != roi.size().
std::string RenderHeatMap(ImageFormat format, const geometry::Scene& scene,
                          const coverage::RoiSamples& roi, const std::vector<uint16_t>& n,
                          const layout::Layout& layout,
                          const HeatMapOptions& options = {}, MapFrame* frame = nullptr);

// RenderHeatMap to `path` by its extension, written atomically. Throws
// vantage::InputError(path, 0, "", ...) for an unsupported extension or when the
// file cannot be written.
void WriteHeatMap(const std::string& path, const geometry::Scene& scene,
                  const coverage::RoiSamples& roi, const std::vector<uint16_t>& n,
                  const layout::Layout& layout, const HeatMapOptions& options = {});

// The fill colour (r, g, b in [0, 1]) of coverage count n, as drawn.
Eigen::Vector3d HeatMapColour(int n, int k, int n_max);

}  // namespace vantage::report

#pragma once
// Point lists for `roi.points_file` (docs/scene-format.md): CSV with x, y, z
// columns (an optional header naming them, an optional `weights` column) or a
// PLY point cloud (ASCII or binary little-endian; vertex x, y, z as float or
// double). Private to geometry/ (the scene loader reads them at load time).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace vantage::geometry::detail {

struct PointList {
  std::vector<Eigen::Vector3d> points;  // as written in the file (world, m)
  std::vector<double> weights;          // one per point, or empty without a column
};

// Reads `path` by its extension (.csv or .ply, case-insensitive). Throws
// InputError(path, line, field, problem) on bad content, with the 1-based line
// for CSV and PLY headers (0 for binary bodies and unreadable files).
PointList LoadPointList(const std::string& path, const std::string& field);

}  // namespace vantage::geometry::detail

#include "vantage/coverage/roi.hpp"

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <tuple>

#include "roi_from_room.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/format.hpp"

namespace vantage::coverage {
namespace {

using vantage::InputError;

constexpr double kMaxGridPoints = 1e8;  // ~4 GB of GridPoint: not a real ROI

using geometry::Num;

// Points within tol of an edge count as inside.
using geometry::InPolygonXy;

bool InBox(const geometry::Box& b, const Eigen::Vector3d& p, double tol) {
  const Eigen::Vector3d local =
      Eigen::AngleAxisd(-b.yaw, Eigen::Vector3d::UnitZ()) * (p - b.center);
  return (local.cwiseAbs().array() <= b.half_extents.array() + tol).all();
}

bool InRoiShapes(const geometry::RoiSpec& roi, const Eigen::Vector3d& p, double tol) {
  for (const auto& b : roi.boxes)
    if ((p.array() >= b.min.array() - tol).all() &&
        (p.array() <= b.max.array() + tol).all())
      return true;
  for (const auto& poly : roi.polygons)
    if (p.z() >= poly.z_min - tol && p.z() <= poly.z_max + tol &&
        InPolygonXy(poly.xy, p.head<2>(), tol))
      return true;
  return false;
}

// Exclusions and room solids (boxes, prisms) are closed; tol makes the surface
// decision robust. Indexed by a uniform xy grid of their bounding boxes, so a
// point tests only the solids near it (a room with 300 000 boxes validated in
// minutes when every point tested every box).
class Solids {
 public:
  Solids(const geometry::Scene& scene, double tol) : scene_(scene), tol_(tol) {
    for (size_t i = 0; i < scene.roi.exclusions.size(); ++i)
      Add({Kind::kExclusion, i}, BoxBounds(scene.roi.exclusions[i]));
    for (size_t i = 0; i < scene.room.boxes.size(); ++i)
      Add({Kind::kBox, i}, BoxBounds(scene.room.boxes[i]));
    for (size_t i = 0; i < scene.room.prisms.size(); ++i) {
      Bounds b;
      for (const auto& v : scene.room.prisms[i].xy) {
        b.lo = b.lo.cwiseMin(v);
        b.hi = b.hi.cwiseMax(v);
      }
      Add({Kind::kPrism, i}, b);
    }
    BuildGrid();
  }

  bool Contains(const Eigen::Vector3d& p) const {
    if (solids_.empty()) return false;
    const Eigen::Vector2d q = p.head<2>();
    if (!((q.array() >= lo_.array()).all() && (q.array() <= hi_.array()).all()))
      return false;
    for (size_t s : big_)
      if (Hit(solids_[s], p)) return true;
    for (size_t s : cells_[Cell(q)])
      if (Hit(solids_[s], p)) return true;
    return false;
  }

 private:
  enum class Kind { kExclusion, kBox, kPrism };
  struct Ref {
    Kind kind;
    size_t index;
  };
  struct Bounds {
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY);
    Eigen::Vector2d hi = Eigen::Vector2d::Constant(-INFINITY);
  };

  Bounds BoxBounds(const geometry::Box& b) const {
    Bounds out;
    for (const Eigen::Vector2d& c : b.FloorCorners()) {
      out.lo = out.lo.cwiseMin(c);
      out.hi = out.hi.cwiseMax(c);
    }
    return out;
  }
  void Add(Ref r, Bounds b) {
    b.lo.array() -= tol_;
    b.hi.array() += tol_;
    solids_.push_back(r);
    bounds_.push_back(b);
    lo_ = lo_.cwiseMin(b.lo);
    hi_ = hi_.cwiseMax(b.hi);
  }
  bool Hit(const Ref& r, const Eigen::Vector3d& p) const {
    switch (r.kind) {
      case Kind::kExclusion:
        return InBox(scene_.roi.exclusions[r.index], p, tol_);
      case Kind::kBox:
        return InBox(scene_.room.boxes[r.index], p, tol_);
      case Kind::kPrism: {
        const auto& q = scene_.room.prisms[r.index];
        return p.z() >= q.z_min - tol_ && p.z() <= q.z_max + tol_ &&
               InPolygonXy(q.xy, p.head<2>(), tol_);
      }
    }
    return false;
  }
  size_t Cell(const Eigen::Vector2d& q) const {
    const auto index = [&](int a) {
      const double c = std::floor((q[a] - lo_[a]) / cell_);
      return static_cast<size_t>(std::clamp(c, 0.0, static_cast<double>(n_[a] - 1)));
    };
    return index(1) * n_[0] + index(0);
  }
  void BuildGrid() {
    if (solids_.empty()) return;
    // About 4 cells per solid (at least 1024 in all), square cells.
    const Eigen::Vector2d extent = (hi_ - lo_).cwiseMax(1e-9);
    const double cells = 4.0 * static_cast<double>(solids_.size()) + 1024.0;
    cell_ = std::sqrt(extent.x() * extent.y() / cells);
    cell_ = std::max({cell_, extent.x() / 4096.0, extent.y() / 4096.0});
    for (int a = 0; a < 2; ++a)
      n_[a] = static_cast<size_t>(std::floor(extent[a] / cell_)) + 1;
    cells_.assign(n_[0] * n_[1], {});
    for (size_t s = 0; s < solids_.size(); ++s) {
      const size_t c0 = Cell(bounds_[s].lo), c1 = Cell(bounds_[s].hi);
      const size_t i0 = c0 % n_[0], j0 = c0 / n_[0], i1 = c1 % n_[0], j1 = c1 / n_[0];
      if ((i1 - i0 + 1) * (j1 - j0 + 1) > 64) {
        big_.push_back(s);
        continue;
      }
      for (size_t j = j0; j <= j1; ++j)
        for (size_t i = i0; i <= i1; ++i) cells_[j * n_[0] + i].push_back(s);
    }
  }

  const geometry::Scene& scene_;
  double tol_;
  std::vector<Ref> solids_;
  std::vector<Bounds> bounds_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Constant(INFINITY);
  Eigen::Vector2d hi_ = Eigen::Vector2d::Constant(-INFINITY);
  double cell_ = 1.0;
  size_t n_[2] = {1, 1};
  std::vector<std::vector<size_t>> cells_;
  std::vector<size_t> big_;  // solids over more than 64 cells: tested everywhere
};

struct GridPoint {
  Eigen::Vector3i ijk;
  Eigen::Vector3d p;
};

void SortGrid(std::vector<GridPoint>* pts) {
  std::sort(pts->begin(), pts->end(), [](const GridPoint& a, const GridPoint& b) {
    return std::tie(a.ijk.z(), a.ijk.y(), a.ijk.x()) <
           std::tie(b.ijk.z(), b.ijk.y(), b.ijk.x());
  });
}

RoiSamples Pack(const std::vector<GridPoint>& pts, double step,
                const Eigen::Vector3d& origin) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(pts.size());
  for (const auto& g : pts) p.push_back(g.p);
  RoiSamples s = MakeSamples(p);
  s.step_m = step;
  s.origin = origin;
  s.ijk.reserve(pts.size());
  for (const auto& g : pts) s.ijk.push_back(g.ijk);
  return s;
}

// The lattice point that grid index 0 stands for on one axis, before the
// shapes' bounds are applied (GridOrigin in scene.hpp).
Eigen::Vector3d LatticeOrigin(const geometry::RoiSpec& roi, const Eigen::Vector3d& lo) {
  switch (roi.origin_mode) {
    case geometry::GridOrigin::kMinCorner:
      return lo;
    case geometry::GridOrigin::kCellCentred:
      return lo + Eigen::Vector3d::Constant(0.5 * roi.step_m);
    case geometry::GridOrigin::kExplicit:
      return roi.origin;
  }
  return lo;
}

std::vector<GridPoint> SampleShapes(const geometry::Scene& scene, double step,
                                    Eigen::Vector3d* origin) {
  const auto& roi = scene.roi;
  Eigen::Vector3d lo, hi;
  if (!geometry::RoiShapeBounds(roi, scene.room, &lo, &hi))
    throw InputError(scene.source_path, 0, "roi",
                     "no grid points: no boxes, polygons or from_room");
  if (!lo.allFinite() || !hi.allFinite())
    throw InputError(scene.source_path, 0, "roi",
                     "no grid points: shapes are not finite");
  // Lattice points lattice + (first + i) * step, i in [0, n), within [lo, hi]
  // (up to kGridIndexEpsilon); each point is computed from its absolute index so
  // two scenes on the same lattice give bit-identical points.
  const Eigen::Vector3d lattice = LatticeOrigin(roi, lo);
  Eigen::Vector3i first, n;
  double total = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double extent = hi[a] - lo[a];
    if (extent < 0.0)
      throw InputError(
          scene.source_path, 0, "roi",
          "no grid points: a shape has max < min (got extent " + Num(extent) + ")");
    const double i0 = std::ceil((lo[a] - lattice[a]) / step - kGridIndexEpsilon);
    const double i1 = std::floor((hi[a] - lattice[a]) / step + kGridIndexEpsilon);
    const double cells = std::max(0.0, i1 - i0 + 1.0);
    total *= cells;
    if (total > kMaxGridPoints || std::abs(i0) > kMaxGridPoints)
      throw InputError(
          scene.source_path, 0, "roi",
          "too many grid points for the step (got step " + Num(step) + " m)");
    first[a] = static_cast<int>(i0);
    n[a] = static_cast<int>(cells);
  }
  *origin = lattice + step * first.cast<double>();
  const double tol = kShapeTolerance * step;
  const Solids solids(scene, tol);
  std::optional<detail::RoomClearance> clearance;
  if (roi.from_room && scene.room.shell) clearance.emplace(scene, tol);
  // The from_room test is the same at every height: once per column
  // (-1 unknown, 0 out, 1 in).
  std::vector<int8_t> column(static_cast<size_t>(n.x()) * static_cast<size_t>(n.y()), -1);
  std::vector<GridPoint> pts;
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const Eigen::Vector3d p =
            lattice + step * (first + Eigen::Vector3i(i, j, k)).cast<double>();
        bool in = InRoiShapes(roi, p, tol);
        if (!in && clearance && clearance->InZRange(p.z())) {
          int8_t& c = column[static_cast<size_t>(j) * n.x() + i];
          if (c < 0) c = clearance->ContainsXy(p.head<2>()) ? 1 : 0;
          in = c == 1;
        }
        if (!in || solids.Contains(p)) continue;
        pts.push_back({Eigen::Vector3i(i, j, k), p});
      }
  return pts;
}

// roi.points_file: the file's points minus exclusions and room solids; not a
// grid (no ijk), in file order.
RoiSamples SamplePointList(const geometry::Scene& scene) {
  const Solids solids(scene, kShapeTolerance * scene.roi.step_m);
  std::vector<Eigen::Vector3d> kept;
  for (const Eigen::Vector3d& p : scene.roi.points)
    if (!solids.Contains(p)) kept.push_back(p);
  if (kept.empty())
    throw InputError(scene.source_path, 0, "roi.points_file",
                     "every point lies in an exclusion or a room solid (got " +
                         std::to_string(scene.roi.points.size()) + " points)");
  return MakeSamples(kept);
}

// Runs `read` with stderr (fd 2) going to a temporary file and returns what was
// written there: OctoMap reports its problems as "WARNING: ..." / "ERROR: ..." on
// stderr, which belong in the InputError, not beside it.
template <class Read>
std::string CapturingStderr(Read&& read) {
  std::fflush(stderr);
  FILE* tmp = std::tmpfile();
  const int saved = tmp != nullptr ? dup(2) : -1;
  if (saved < 0) {
    if (tmp != nullptr) std::fclose(tmp);
    read();
    return {};
  }
  dup2(fileno(tmp), 2);
  auto restore = [&] {
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
  };
  try {
    read();
  } catch (...) {
    restore();
    std::fclose(tmp);
    throw;
  }
  restore();
  std::string text;
  std::rewind(tmp);
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, tmp)) > 0 && text.size() < 4096;)
    text.append(buf, n);
  std::fclose(tmp);
  // One line: the library's messages joined, trailing space trimmed.
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

std::unique_ptr<octomap::OcTree> ReadOctree(const geometry::Scene& scene,
                                            const std::string& path) {
  const auto fail = [&](const std::string& problem, const std::string& said) {
    throw InputError(scene.source_path, 0, "roi.octomap",
                     problem + " (got " + path + ")" +
                         (said.empty() ? "" : ": OctoMap says: " + said));
  };
  const bool binary = path.size() >= 3 && path.compare(path.size() - 3, 3, ".bt") == 0;
  if (binary) {
    auto tree = std::make_unique<octomap::OcTree>(0.1);
    bool ok = false;
    const std::string said = CapturingStderr([&] { ok = tree->readBinary(path); });
    if (!ok) fail("cannot read OctoMap binary file", said);
    return tree;
  }
  std::unique_ptr<octomap::AbstractOcTree> any;
  const std::string said =
      CapturingStderr([&] { any.reset(octomap::AbstractOcTree::read(path)); });
  if (!any) fail("cannot read OctoMap file", said);
  auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
  if (!tree)
    throw InputError(scene.source_path, 0, "roi.octomap",
                     "OctoMap file is not an OcTree (got " + any->getTreeType() + ")");
  any.release();
  return std::unique_ptr<octomap::OcTree>(tree);
}

std::vector<GridPoint> SampleOctomap(const geometry::Scene& scene, double* step,
                                     Eigen::Vector3d* origin) {
  const auto tree = ReadOctree(scene, *scene.roi.octomap_file);
  const double res = tree->getResolution();
  const unsigned depth = tree->getTreeDepth();
  const bool want_occupied = scene.roi.octomap_cells == geometry::OctomapCells::kOccupied;
  std::vector<octomap::OcTreeKey> keys;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (tree->isNodeOccupied(*it) != want_occupied) continue;
    // A pruned leaf stands for 2^(depth - d) cells per axis from its index key.
    const octomap::OcTreeKey base = it.getIndexKey();
    const unsigned side = 1u << (depth - it.getDepth());
    if (static_cast<double>(keys.size()) + double(side) * side * side > kMaxGridPoints)
      throw InputError(scene.source_path, 0, "roi.octomap", "too many cells");
    for (unsigned a = 0; a < side; ++a)
      for (unsigned b = 0; b < side; ++b)
        for (unsigned c = 0; c < side; ++c)
          keys.emplace_back(static_cast<octomap::key_type>(base[0] + a),
                            static_cast<octomap::key_type>(base[1] + b),
                            static_cast<octomap::key_type>(base[2] + c));
  }
  *step = res;
  // An empty tree (a truncated or garbled file OctoMap reads without complaint)
  // is the file's fault, not the shapes'.
  if (keys.empty())
    throw InputError(scene.source_path, 0, "roi.octomap",
                     std::string("the OctoMap has no ") +
                         (want_occupied ? "occupied" : "free") + " cells (got " +
                         *scene.roi.octomap_file + ", " +
                         std::to_string(tree->getNumLeafNodes()) + " leaf nodes)");
  octomap::OcTreeKey min_key = keys.front();
  for (const auto& k : keys)
    for (int a = 0; a < 3; ++a) min_key[a] = std::min(min_key[a], k[a]);
  for (int a = 0; a < 3; ++a) (*origin)[a] = tree->keyToCoord(min_key[a]);
  const bool clip = !scene.roi.boxes.empty() || !scene.roi.polygons.empty();
  const double tol = kShapeTolerance * res;
  const Solids solids(scene, tol);
  std::vector<GridPoint> pts;
  for (const auto& k : keys) {
    const Eigen::Vector3d p(tree->keyToCoord(k[0]), tree->keyToCoord(k[1]),
                            tree->keyToCoord(k[2]));
    if (clip && !InRoiShapes(scene.roi, p, tol)) continue;
    if (solids.Contains(p)) continue;
    pts.push_back(
        {Eigen::Vector3i(k[0] - min_key[0], k[1] - min_key[1], k[2] - min_key[2]), p});
  }
  return pts;
}

}  // namespace

RoiSamples MakeSamples(const std::vector<Eigen::Vector3d>& points) {
  RoiSamples s;
  s.count = points.size();
  const size_t padded = (points.size() + kRoiPadding - 1) / kRoiPadding * kRoiPadding;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  s.x.assign(padded, nan);
  s.y.assign(padded, nan);
  s.z.assign(padded, nan);
  for (size_t i = 0; i < points.size(); ++i) {
    s.x[i] = static_cast<float>(points[i].x());
    s.y[i] = static_cast<float>(points[i].y());
    s.z[i] = static_cast<float>(points[i].z());
  }
  return s;
}

RoiSamples SampleRoi(const geometry::Scene& scene) {
  if (!scene.roi.points.empty()) return SamplePointList(scene);
  double step = scene.roi.step_m;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<GridPoint> pts;
  if (scene.roi.octomap_file) {
    pts = SampleOctomap(scene, &step, &origin);
  } else {
    if (!(step > 0.0) || !std::isfinite(step))
      throw InputError(scene.source_path, 0, "roi.step",
                       "step must be a positive number (got " + Num(step) + ")");
    pts = SampleShapes(scene, step, &origin);
  }
  if (pts.empty())
    throw InputError(scene.source_path, 0, "roi",
                     std::string("no grid points inside the ROI shapes after removing "
                                 "exclusions and room solids") +
                         (scene.roi.from_room ? " and the from_room clearances" : "") +
                         " (got 0 points)");
  SortGrid(&pts);
  return Pack(pts, step, origin);
}

}  // namespace vantage::coverage

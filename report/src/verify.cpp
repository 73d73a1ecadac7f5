// As-built verification: deviations, corrections, coverage with measured poses.

#include "vantage/report/verify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/ray_caster.hpp"
#include "vantage/coverage/report.hpp"
#include "vantage/coverage/roi.hpp"
#include "vantage/geometry/units.hpp"

namespace vantage::report {
namespace {

using geometry::RadToDeg;

std::string Fmt(const char* format, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, format, std::abs(v) < 5e-7 ? 0.0 : v);
  return buf;
}

// Mounting frame axes (world): along the rail, towards the room, up.
struct MountFrame {
  Eigen::Vector3d along = Eigen::Vector3d::UnitX();
  Eigen::Vector3d inward = Eigen::Vector3d::UnitY();
  int edge = -1;        // rail edge holding the camera (-1 free)
  int edge_start = -1;  // vertex index at the start of that edge
  int edge_end = -1;    // vertex index at its end (closed rails wrap to 0)
};

MountFrame FrameFor(const geometry::Scene& scene, const layout::PlacedCamera& planned) {
  MountFrame f;
  const geometry::Rail* rail =
      planned.rail ? scene.FindRail(planned.rail->rail_id) : nullptr;
  if (rail != nullptr) {
    const int e = rail->EdgeAt(planned.rail->state.s);
    const Eigen::Vector3d a = rail->vertices()[e], b = rail->vertices()[e + 1];
    Eigen::Vector3d d(b.x() - a.x(), b.y() - a.y(), 0.0);
    f.along = d.normalized();
    const double n = rail->EdgeNormalYaw(e);
    f.inward = Eigen::Vector3d(std::cos(n), std::sin(n), 0.0);
    f.edge = e;
    f.edge_start = e;
    const int vertices =
        static_cast<int>(rail->vertices().size()) - (rail->closed() ? 1 : 0);
    f.edge_end = (e + 1) % std::max(vertices, 1);
    if (!rail->closed()) f.edge_end = e + 1;
  } else if (const geometry::Surface* surface =
                 planned.surface ? scene.FindSurface(planned.surface->surface_id)
                                 : nullptr) {
    // Along the surface's u axis; "inward" is its v axis on a ceiling, the
    // normal (away from the wall) on a patch.
    f.along = surface->u_axis();
    f.inward = surface->kind() == geometry::SurfaceKind::kCeiling ? surface->v_axis()
                                                                  : surface->normal();
  } else {
    const double y = planned.orientation.yaw;
    f.along = Eigen::Vector3d(std::cos(y), std::sin(y), 0.0);
    f.inward = Eigen::Vector3d(-std::sin(y), std::cos(y), 0.0);
  }
  return f;
}

std::string Mm(double m) { return Fmt("%.0f mm", std::abs(m) * 1000.0); }
std::string DegText(double rad) { return Fmt("%.1f deg", std::abs(RadToDeg(rad))); }

std::vector<std::string> Corrections(const CameraCheck& c, const MountFrame& f,
                                     const geometry::Tolerances& tol) {
  std::vector<std::string> out;
  if (!c.position_ok) {
    // Every component that matters: fixing only the largest may not suffice.
    const double tiny = std::max(0.001, 0.1 * tol.translation_m);
    const Eigen::Vector3d& e = c.error_mount;
    if (std::abs(e.x()) >= tiny) {
      if (f.edge >= 0)
        out.push_back(
            "slide " + Mm(e.x()) + " along the rail towards V" +
            std::to_string(e.x() > 0 ? f.edge_start : f.edge_end) +
            (e.x() > 0 ? " (decreasing distance s)" : " (increasing distance s)"));
      else
        out.push_back("move " + Mm(e.x()) + (e.x() > 0 ? " backwards" : " forwards") +
                      " (along the planned viewing direction)");
    }
    if (std::abs(e.y()) >= tiny) {
      if (f.edge >= 0)
        out.push_back(
            "move " + Mm(e.y()) +
            (e.y() > 0 ? " closer to the wall" : " away from the wall (into the room)"));
      else
        out.push_back("move " + Mm(e.y()) +
                      (e.y() > 0 ? " to the right" : " to the left") +
                      " (seen from behind the camera)");
    }
    if (std::abs(e.z()) >= tiny)
      out.push_back((e.z() > 0 ? "lower by " : "raise by ") + Mm(e.z()));
  }
  if (!c.yaw_ok)
    out.push_back("turn " + DegText(c.yaw_error_rad) +
                  (c.yaw_error_rad > 0 ? " right (clockwise seen from above)"
                                       : " left (counter-clockwise seen from above)"));
  if (!c.pitch_ok)
    out.push_back("tilt " + DegText(c.pitch_error_rad) +
                  (c.pitch_error_rad > 0 ? " up (less steep)" : " further down"));
  if (!c.roll_ok)
    out.push_back(
        "roll " + DegText(c.roll_error_rad) +
        (c.roll_error_rad > 0
             ? " counter-clockwise seen from behind the camera (lower its left side)"
             : " clockwise seen from behind the camera (lower its right side)"));
  return out;
}

CoverageCheck Summarise(const coverage::RoiSamples& roi,
                        const std::vector<coverage::Bitset>& visible, int k,
                        size_t max_regions) {
  CoverageCheck out;
  const coverage::CoverageReport r = coverage::Summarize(visible, roi.size(), k);
  out.points = r.points;
  out.uncovered = r.points - r.k_covered;
  out.sum_n = r.sum_n;
  out.min_n = r.min_n;
  out.mean_n = r.mean_n;
  if (visible.empty()) out.uncovered = r.points;
  std::vector<size_t> low;
  for (size_t i = 0; i < roi.size(); ++i)
    if (r.n.empty() || r.n[i] < k) low.push_back(i);
  // Connected components over the grid indices (26-neighbourhood); points of a
  // non-grid ROI are their own regions.
  std::vector<UncoveredRegion> regions;
  std::vector<char> done(low.size(), 0);
  std::unordered_map<int64_t, size_t> where;  // grid key -> index into `low`
  auto key = [](const Eigen::Vector3i& g) {
    return (static_cast<int64_t>(g.z()) << 42) ^ (static_cast<int64_t>(g.y()) << 21) ^
           static_cast<int64_t>(g.x());
  };
  const bool grid = roi.is_grid();
  if (grid)
    for (size_t a = 0; a < low.size(); ++a) where.emplace(key(roi.ijk[low[a]]), a);
  for (size_t a = 0; a < low.size(); ++a) {
    if (done[a]) continue;
    UncoveredRegion region;
    region.min = region.max = roi.point(low[a]);
    std::vector<size_t> stack = {a};
    done[a] = 1;
    while (!stack.empty()) {
      const size_t b = stack.back();
      stack.pop_back();
      const Eigen::Vector3d p = roi.point(low[b]);
      ++region.points;
      region.centroid += p;
      region.min = region.min.cwiseMin(p);
      region.max = region.max.cwiseMax(p);
      if (!grid) continue;
      const Eigen::Vector3i g = roi.ijk[low[b]];
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const auto it = where.find(key(g + Eigen::Vector3i(dx, dy, dz)));
            if (it == where.end() || done[it->second]) continue;
            done[it->second] = 1;
            stack.push_back(it->second);
          }
    }
    region.centroid /= static_cast<double>(region.points);
    regions.push_back(region);
  }
  std::stable_sort(regions.begin(), regions.end(),
                   [](const UncoveredRegion& a, const UncoveredRegion& b) {
                     return a.points > b.points;
                   });
  out.regions_total = regions.size();
  if (regions.size() > max_regions) regions.resize(max_regions);
  out.regions = std::move(regions);
  return out;
}

nlohmann::ordered_json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::ordered_json Ypr(const geometry::YawPitchRoll& o) {
  return {{"yaw_deg", RadToDeg(o.yaw)},
          {"pitch_deg", RadToDeg(o.pitch)},
          {"roll_deg", RadToDeg(o.roll)}};
}

nlohmann::ordered_json CoverageJson(const CoverageCheck& c) {
  nlohmann::ordered_json regions = nlohmann::ordered_json::array();
  for (const UncoveredRegion& r : c.regions)
    regions.push_back({{"points", r.points},
                       {"min", Vec(r.min)},
                       {"max", Vec(r.max)},
                       {"centroid", Vec(r.centroid)}});
  return {{"points", c.points}, {"uncovered", c.uncovered},
          {"sum_n", c.sum_n},   {"min_n", c.min_n},
          {"mean_n", c.mean_n}, {"regions_total", c.regions_total},
          {"regions", regions}};
}

}  // namespace

const char* ToString(CameraVerdict verdict) {
  switch (verdict) {
    case CameraVerdict::kPass:
      return "PASS";
    case CameraVerdict::kAdjust:
      return "ADJUST";
    case CameraVerdict::kMissing:
      return "MISSING";
    case CameraVerdict::kUnplanned:
      return "UNPLANNED";
  }
  return "?";
}

std::string VerifyOptions::validate() const {
  if (tolerances)
    if (std::string why = tolerances->validate(); !why.empty()) return why;
  if (max_regions < 1) return "max_regions must be >= 1";
  return {};
}

bool VerifyReport::all_pass() const {
  for (const CameraCheck& c : cameras)
    if (c.verdict != CameraVerdict::kPass) return false;
  return true;
}

CameraCheck CheckCamera(const geometry::Scene& scene, const layout::PlacedCamera* planned,
                        const layout::AsBuiltCamera* built,
                        const geometry::Tolerances& tol) {
  if (planned == nullptr && built == nullptr)
    throw std::invalid_argument("CheckCamera: planned and built are both null");
  CameraCheck c;
  c.id = planned ? planned->id : built->id;
  if (planned) {
    c.planned_position = planned->position;
    c.planned = planned->orientation;
    if (planned->rail) c.rail_id = planned->rail->rail_id;
    if (planned->surface) c.surface_id = planned->surface->surface_id;
  }
  if (built) {
    c.built_position = built->position;
    c.built = built->orientation();
  }
  if (!planned) {
    c.verdict = CameraVerdict::kUnplanned;
    c.corrections.push_back("not in the plan: check its id, or remove it");
    return c;
  }
  if (!built) {
    c.verdict = CameraVerdict::kMissing;
    c.corrections.push_back("not in the as-built file: install or calibrate it");
    return c;
  }
  const MountFrame f = FrameFor(scene, *planned);
  c.error_world = c.built_position - c.planned_position;
  c.error_mount = {c.error_world.dot(f.along), c.error_world.dot(f.inward),
                   c.error_world.z()};
  c.position_error_m = c.error_world.norm();
  c.yaw_error_rad = geometry::WrapAngle(c.built.yaw - c.planned.yaw);
  c.pitch_error_rad = geometry::WrapAngle(c.built.pitch - c.planned.pitch);
  c.roll_error_rad = geometry::WrapAngle(c.built.roll - c.planned.roll);
  // A hair of slack so a camera exactly at its tolerance (a round-tripped file)
  // passes.
  constexpr double kSlackRad = 1e-9, kSlackM = 1e-9;
  c.position_ok = c.position_error_m <= tol.translation_m + kSlackM;
  c.yaw_ok = std::abs(c.yaw_error_rad) <= tol.angle_rad + kSlackRad;
  c.pitch_ok = std::abs(c.pitch_error_rad) <= tol.angle_rad + kSlackRad;
  c.roll_ok = std::abs(c.roll_error_rad) <= tol.angle_rad + tol.roll_rad + kSlackRad;
  const bool pass = c.position_ok && c.yaw_ok && c.pitch_ok && c.roll_ok;
  c.verdict = pass ? CameraVerdict::kPass : CameraVerdict::kAdjust;
  if (!pass) c.corrections = Corrections(c, f, tol);
  return c;
}

VerifyReport Verify(const geometry::Scene& scene, const layout::Layout& layout,
                    const layout::AsBuilt& as_built, const VerifyOptions& options) {
  if (const std::string why = options.validate(); !why.empty())
    throw std::invalid_argument("VerifyOptions: " + why);
  VerifyReport report;
  report.tolerances = options.tolerances.value_or(scene.camera.tolerances);
  report.k = std::max(1, scene.requirements.k);
  report.out_of_bounds = layout::OutOfBounds(layout, scene);

  std::vector<geometry::Pose> poses;
  std::vector<size_t> pose_camera;  // index into report.cameras
  for (const layout::PlacedCamera& planned : layout.cameras) {
    const layout::AsBuiltCamera* built = as_built.Find(planned.id);
    report.cameras.push_back(CheckCamera(scene, &planned, built, report.tolerances));
    if (built) {
      poses.push_back(built->world_T_camera());
      pose_camera.push_back(report.cameras.size() - 1);
    }
  }
  for (const layout::AsBuiltCamera& built : as_built.cameras)
    if (layout.Find(built.id) == nullptr) {
      report.cameras.push_back(CheckCamera(scene, nullptr, &built, report.tolerances));
      poses.push_back(built.world_T_camera());
      pose_camera.push_back(report.cameras.size() - 1);
    }

  const coverage::RoiSamples roi = coverage::SampleRoi(scene);
  std::shared_ptr<const coverage::RayCaster> occluder;
  if (options.occlusion && scene.requirements.occlusion && !scene.room.empty()) {
    const geometry::TriangleMesh mesh = scene.room.Triangulate();
    if (mesh.num_triangles() > 0)
      occluder = std::make_shared<coverage::EmbreeRayCaster>(mesh);
  }
  report.occlusion = occluder != nullptr;
  coverage::CoverageOptions cov;
  cov.occlusion = report.occlusion;
  const coverage::CoverageEngine full(roi, scene.camera.FullFov(), occluder, cov);
  const coverage::CoverageEngine reduced(roi, scene.camera.ReducedFov(), occluder, cov);
  const std::vector<coverage::Bitset> vis_full = full.VisibleMany(poses);
  const std::vector<coverage::Bitset> vis_reduced = reduced.VisibleMany(poses);
  for (size_t p = 0; p < poses.size(); ++p) {
    report.cameras[pose_camera[p]].visible_full = vis_full[p].Count();
    report.cameras[pose_camera[p]].visible_reduced = vis_reduced[p].Count();
  }
  report.full = Summarise(roi, vis_full, report.k, options.max_regions);
  report.reduced = Summarise(roi, vis_reduced, report.k, options.max_regions);
  if (options.volume) {
    std::shared_ptr<const coverage::CellOccluders> cells_occluders;
    if (report.occlusion)
      cells_occluders = std::make_shared<coverage::CellOccluders>(
          coverage::MakeCellOccluders(scene.room, scene.roi.exclusions));
    auto count = [&](const geometry::FovLimits& fov,
                     const std::vector<coverage::Bitset>& samples) {
      const coverage::CoverageEngine cells =
          coverage::MakeCellEngine(roi, fov, cells_occluders, cov, scene.source_path);
      return coverage::CountVolume(samples, cells.VisibleMany(poses), roi.size(),
                                   report.k);
    };
    report.volume_full = count(scene.camera.FullFov(), vis_full);
    report.volume_reduced = count(scene.camera.ReducedFov(), vis_reduced);
  }
  return report;
}

std::string FormatVerifyReport(const VerifyReport& r) {
  std::string out;
  const geometry::Tolerances& t = r.tolerances;
  size_t planned = 0, measured = 0, adjust = 0;
  for (const CameraCheck& c : r.cameras) {
    planned += c.verdict != CameraVerdict::kUnplanned;
    measured += c.verdict != CameraVerdict::kMissing;
    adjust += c.verdict != CameraVerdict::kPass;
  }
  out += "As-built check: " + std::to_string(planned) + " planned, " +
         std::to_string(measured) + " measured; tolerances: yaw/pitch " +
         Fmt("%.1f deg", RadToDeg(t.angle_rad)) + ", roll " +
         Fmt("%.1f deg", RadToDeg(t.angle_rad + t.roll_rad)) + ", position " +
         Fmt("%.0f mm", t.translation_m * 1000.0) + "\n\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %-9s %25s %7s %8s %8s %8s\n", "camera",
                "verdict", "error along/in/up (mm)", "|d| mm", "yaw", "pitch", "roll");
  out += line;
  for (const CameraCheck& c : r.cameras) {
    if (c.verdict == CameraVerdict::kMissing || c.verdict == CameraVerdict::kUnplanned) {
      std::snprintf(line, sizeof line, "%-12s %-9s\n", c.id.c_str(), ToString(c.verdict));
      out += line;
      continue;
    }
    char err[64];
    std::snprintf(err, sizeof err, "%+.0f / %+.0f / %+.0f", c.error_mount.x() * 1000.0,
                  c.error_mount.y() * 1000.0, c.error_mount.z() * 1000.0);
    auto angle = [](double rad, bool ok) {
      char b[32];
      std::snprintf(b, sizeof b, "%+.2f%s", RadToDeg(rad), ok ? " " : "!");
      return std::string(b);
    };
    std::snprintf(line, sizeof line, "%-12s %-9s %25s %6.0f%s %8s %8s %8s\n",
                  c.id.c_str(), ToString(c.verdict), err, c.position_error_m * 1000.0,
                  c.position_ok ? " " : "!", angle(c.yaw_error_rad, c.yaw_ok).c_str(),
                  angle(c.pitch_error_rad, c.pitch_ok).c_str(),
                  angle(c.roll_error_rad, c.roll_ok).c_str());
    out += line;
  }
  out += "(errors are as-built minus planned; ! = beyond tolerance; angles in deg)\n";
  bool any = false;
  for (const CameraCheck& c : r.cameras)
    for (const std::string& todo : c.corrections) {
      if (!any) out += "\nCorrections:\n";
      any = true;
      out += "  " + c.id + ": " + todo + "\n";
    }
  auto coverage_line = [&](const char* name, const CoverageCheck& c) {
    char b[256];
    std::snprintf(b, sizeof b,
                  "  %-12s %zu of %zu points covered by >= %d camera%s, %zu below; "
                  "min n %d, mean n %.2f\n",
                  name, c.points - c.uncovered, c.points, r.k, r.k == 1 ? "" : "s",
                  c.uncovered, c.min_n, c.mean_n);
    return std::string(b);
  };
  out += std::string("\nCoverage with the as-built poses (occlusion ") +
         (r.occlusion ? "on" : "off") + "):\n";
  out += coverage_line("full FOV:", r.full);
  out += coverage_line("reduced FOV:", r.reduced);
  auto volume_line = [&](const char* name, const coverage::VolumeCounts& v) {
    char b[256];
    std::snprintf(b, sizeof b,
                  "  %-12s %zu of %zu cells certified, %zu uncertain, %zu uncovered\n",
                  name, v.covered, v.cells, v.uncertain, v.uncovered);
    return std::string(b);
  };
  if (r.volume_full && r.volume_reduced) {
    out +=
        "Volume (each point's cell covered in full by one camera, "
        "docs/coverage.md):\n";
    out += volume_line("full FOV:", *r.volume_full);
    out += volume_line("reduced FOV:", *r.volume_reduced);
  }
  if (r.full.uncovered > 0) {
    out += "\nUncovered regions (full FOV), " + std::to_string(r.full.regions_total) +
           " in all, largest first:\n";
    for (const UncoveredRegion& g : r.full.regions) {
      char b[256];
      std::snprintf(b, sizeof b,
                    "  %5zu points, x %.2f..%.2f, y %.2f..%.2f, z %.2f..%.2f m "
                    "(centre %.2f, %.2f, %.2f)\n",
                    g.points, g.min.x(), g.max.x(), g.min.y(), g.max.y(), g.min.z(),
                    g.max.z(), g.centroid.x(), g.centroid.y(), g.centroid.z());
      out += b;
    }
    if (r.full.regions_total > r.full.regions.size())
      out += "  ... " + std::to_string(r.full.regions_total - r.full.regions.size()) +
             " more\n";
  } else if (r.reduced.uncovered > 0) {
    out += "  (complete with the full FOV; the reduced FOV misses " +
           std::to_string(r.reduced.uncovered) +
           " points: less margin for later drift than planned)\n";
  }
  for (const std::string& problem : r.out_of_bounds)
    out += "warning: planned camera out of bounds: " + problem + "\n";
  out += "\nResult: ";
  out +=
      r.all_pass() ? "all cameras PASS" : std::to_string(adjust) + " camera(s) need work";
  out += r.coverage_complete() ? "; coverage complete" : "; coverage INCOMPLETE";
  out += " -> exit " + std::to_string(r.exit_code()) + "\n";
  return out;
}

std::string VerifyReportToJson(const VerifyReport& r) {
  nlohmann::ordered_json cameras = nlohmann::ordered_json::array();
  for (const CameraCheck& c : r.cameras) {
    nlohmann::ordered_json j = {{"id", c.id}, {"verdict", ToString(c.verdict)}};
    if (!c.rail_id.empty()) j["rail_id"] = c.rail_id;
    if (!c.surface_id.empty()) j["surface_id"] = c.surface_id;
    if (c.verdict != CameraVerdict::kUnplanned) {
      j["planned"] = {{"position", Vec(c.planned_position)},
                      {"orientation", Ypr(c.planned)}};
    }
    if (c.verdict != CameraVerdict::kMissing) {
      j["built"] = {{"position", Vec(c.built_position)}, {"orientation", Ypr(c.built)}};
      j["visible_full"] = c.visible_full;
      j["visible_reduced"] = c.visible_reduced;
    }
    if (c.verdict == CameraVerdict::kPass || c.verdict == CameraVerdict::kAdjust) {
      j["error"] = {{"position_world_m", Vec(c.error_world)},
                    {"position_mount_m", Vec(c.error_mount)},
                    {"position_m", c.position_error_m},
                    {"yaw_deg", RadToDeg(c.yaw_error_rad)},
                    {"pitch_deg", RadToDeg(c.pitch_error_rad)},
                    {"roll_deg", RadToDeg(c.roll_error_rad)}};
      j["within_tolerance"] = {{"position", c.position_ok},
                               {"yaw", c.yaw_ok},
                               {"pitch", c.pitch_ok},
                               {"roll", c.roll_ok}};
    }
    j["corrections"] = c.corrections;
    cameras.push_back(j);
  }
  auto volume_json = [](const coverage::VolumeCounts& v) {
    return nlohmann::ordered_json{{"cells", v.cells},
                                  {"certified", v.covered},
                                  {"uncertain", v.uncertain},
                                  {"uncovered", v.uncovered}};
  };
  nlohmann::ordered_json out = {
      {"tolerances",
       {{"angle_deg", RadToDeg(r.tolerances.angle_rad)},
        {"roll_extra_deg", RadToDeg(r.tolerances.roll_rad)},
        {"roll_total_deg", RadToDeg(r.tolerances.angle_rad + r.tolerances.roll_rad)},
        {"translation_m", r.tolerances.translation_m}}},
      {"k", r.k},
      {"occlusion", r.occlusion},
      {"cameras", cameras},
      {"coverage",
       {{"full_fov", CoverageJson(r.full)}, {"reduced_fov", CoverageJson(r.reduced)}}},
      {"out_of_bounds", r.out_of_bounds},
      {"all_pass", r.all_pass()},
      {"coverage_complete", r.coverage_complete()},
      {"exit_code", r.exit_code()}};
  if (r.volume_full && r.volume_reduced)
    out["volume"] = {{"full_fov", volume_json(*r.volume_full)},
                     {"reduced_fov", volume_json(*r.volume_reduced)}};
  return out.dump(2) + "\n";
}

}  // namespace vantage::report

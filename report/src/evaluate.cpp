#include "vantage/report/evaluate.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/volume.hpp"

namespace vantage::report {
namespace {

std::string Percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", 100.0 * share);
  return buf;
}

std::string Pad(std::string s, size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

std::string RailOf(const layout::PlacedCamera& c) {
  if (c.surface) return c.surface->surface_id;
  return c.rail ? c.rail->rail_id : "-";
}

// Number of points per n value, n = 0 .. max n.
std::vector<size_t> Histogram(const std::vector<uint16_t>& n) {
  std::vector<size_t> counts;
  for (uint16_t v : n) {
    if (v >= counts.size()) counts.resize(v + 1, 0);
    ++counts[v];
  }
  return counts;
}

// The sample rule on the grid of half the step: all its points, and those with
// odd indices on every axis (the cell corners of the scene's grid).
void AuditFinerGrid(const geometry::Scene& scene, const layout::Layout& layout,
                    const coverage::CoverageOptions& options, int k,
                    VolumeEvaluation* out) {
  if (scene.roi.octomap_file) return;  // the step is the tree's: no finer grid
  geometry::Scene fine = scene;
  fine.roi.step_m = 0.5 * scene.roi.step_m;
  const coverage::CoverageEngine engine = coverage::MakeEngine(fine, options);
  const coverage::RoiSamples& roi = engine.roi();
  const coverage::Bitset covered =
      coverage::AtLeastK(engine.VisibleMany(layout.Poses()), roi.size(), k);
  out->fine_points = roi.size();
  out->fine_uncovered = roi.size() - covered.Count();
  for (size_t i = 0; i < roi.size(); ++i) {
    const Eigen::Vector3i& ijk = roi.ijk[i];
    if (ijk.x() % 2 == 0 || ijk.y() % 2 == 0 || ijk.z() % 2 == 0) continue;
    ++out->shifted_points;
    out->shifted_uncovered += covered.Test(i) ? 0 : 1;
  }
}

VolumeEvaluation EvaluateVolume(const geometry::Scene& scene,
                                const layout::Layout& layout,
                                const coverage::CoverageOptions& options, int k,
                                const std::vector<coverage::Bitset>& sample_sets) {
  const coverage::CoverageEngine cells = coverage::MakeVolumeEngine(scene, options);
  VolumeEvaluation out;
  coverage::Bitset uncertain;
  out.cells = coverage::CountVolume(sample_sets, cells.VisibleMany(layout.Poses()),
                                    cells.roi().size(), k, &uncertain);
  out.uncertain.assign(cells.roi().size(), 0);
  for (size_t i : uncertain.Indices()) out.uncertain[i] = 1;
  AuditFinerGrid(scene, layout, options, k, &out);
  return out;
}

}  // namespace

std::string EvaluateOptions::validate() const {
  if (k < 0) return "k must be >= 1 (or 0 for the scene's value)";
  if (threads < 0) return "threads must be >= 0";
  return {};
}

Evaluation EvaluateLayout(const geometry::Scene& scene, const layout::Layout& layout,
                          const EvaluateOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw std::invalid_argument("EvaluateLayout: " + problem);
  coverage::CoverageOptions engine_options;
  engine_options.occlusion = options.occlusion;
  engine_options.threads = options.threads;
  const coverage::CoverageEngine engine = coverage::MakeEngine(scene, engine_options);
  Evaluation out;
  out.roi = engine.roi();
  out.occlusion_used = engine.has_occlusion();
  out.occluder_triangles = engine.occluder() ? engine.occluder()->num_triangles() : 0;
  const int k = options.k > 0 ? options.k : scene.requirements.k;
  const std::vector<coverage::Bitset> sets = engine.VisibleMany(layout.Poses());
  out.report = coverage::Summarize(sets, out.roi.size(), k);
  if (options.volume) out.volume = EvaluateVolume(scene, layout, engine_options, k, sets);
  out.out_of_bounds = layout::OutOfBounds(layout, scene);
  return out;
}

std::string FormatReportText(const Evaluation& e, const layout::Layout& layout,
                             const ReportSource& source) {
  const coverage::CoverageReport& r = e.report;
  std::string out;
  char line[256];
  auto row = [&](const char* label, const std::string& value) {
    out.append(Pad(label, 12)).append(value).append("\n");
  };
  row("scene", source.scene_path);
  row("layout", source.layout_path + " (" + std::to_string(layout.cameras.size()) +
                    (layout.cameras.size() == 1 ? " camera)" : " cameras)"));
  row("occlusion", e.occlusion_used
                       ? "on (" + std::to_string(e.occluder_triangles) + " triangles)"
                       : "off");
  row("points", std::to_string(r.points));
  std::snprintf(
      line, sizeof line, "%zu (%s)", r.uncovered,
      Percent(r.points ? static_cast<double>(r.uncovered) / r.points : 0.0).c_str());
  row("uncovered", line);
  std::snprintf(
      line, sizeof line, "%zu of %zu (%s) seen by >= %d camera%s", r.k_covered, r.points,
      Percent(r.points ? static_cast<double>(r.k_covered) / r.points : 0.0).c_str(), r.k,
      r.k == 1 ? "" : "s");
  row("k-covered", line);
  row("sum n", std::to_string(r.sum_n));
  row("min n", std::to_string(r.min_n));
  std::snprintf(line, sizeof line, "%.3f", r.mean_n);
  row("mean n", line);

  if (e.volume) {
    const VolumeEvaluation& v = *e.volume;
    const coverage::VolumeCounts& c = v.cells;
    std::snprintf(line, sizeof line,
                  "%zu cells of %g m: %zu certified, %zu uncertain, %zu uncovered",
                  c.cells, e.roi.step_m, c.covered, c.uncertain, c.uncovered);
    row("volume", line);
    if (v.fine_points > 0) {
      std::snprintf(line, sizeof line, "%zu of %zu points uncovered", v.fine_uncovered,
                    v.fine_points);
      row("finer grid", line);
      std::snprintf(line, sizeof line, "%zu of %zu points uncovered", v.shifted_uncovered,
                    v.shifted_points);
      row("shifted", line);
    }
  }

  size_t id_width = 6, rail_width = 4;
  for (const auto& c : layout.cameras) {
    id_width = std::max(id_width, c.id.size());
    rail_width = std::max(rail_width, RailOf(c).size());
  }
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on some
  // chained operator+ of strings.
  out.append("\n")
      .append(Pad("camera", id_width + 2))
      .append(Pad("mount", rail_width + 2));
  out.append("visible   share\n");
  if (layout.cameras.empty()) out.append("(no cameras)\n");
  for (size_t i = 0; i < layout.cameras.size() && i < r.per_camera_visible.size(); ++i) {
    std::snprintf(line, sizeof line, "%-7zu   %s", r.per_camera_visible[i],
                  Percent(r.per_camera_share[i]).c_str());
    out.append(Pad(layout.cameras[i].id, id_width + 2))
        .append(Pad(RailOf(layout.cameras[i]), rail_width + 2))
        .append(line)
        .append("\n");
  }
  out += "\n";
  if (e.all_k_covered()) {
    std::snprintf(line, sizeof line, "covered: every point is seen by >= %d camera%s\n",
                  r.k, r.k == 1 ? "" : "s");
  } else {
    const size_t short_of = r.points - r.k_covered;
    if (r.k == 1)
      std::snprintf(line, sizeof line, "NOT covered: %zu point%s seen by no camera\n",
                    short_of, short_of == 1 ? "" : "s");
    else
      std::snprintf(line, sizeof line,
                    "NOT covered: %zu point%s seen by fewer than %d cameras\n", short_of,
                    short_of == 1 ? "" : "s", r.k);
  }
  out += line;
  if (e.volume) {
    const coverage::VolumeCounts& c = e.volume->cells;
    if (c.covered == c.cells)
      std::snprintf(
          line, sizeof line,
          "volume certified: every cell is covered in full (docs/coverage.md)\n");
    else
      std::snprintf(line, sizeof line,
                    "volume NOT certified: %zu uncertain and %zu uncovered cell%s\n",
                    c.uncertain, c.uncovered, c.uncertain + c.uncovered == 1 ? "" : "s");
    out += line;
  }
  for (const std::string& problem : e.out_of_bounds)
    out.append("warning: out of bounds: ").append(problem).append("\n");
  return out;
}

std::string FormatReportJson(const Evaluation& e, const layout::Layout& layout,
                             const ReportSource& source) {
  const coverage::CoverageReport& r = e.report;
  nlohmann::ordered_json doc;
  doc["scene"] = source.scene_path;
  doc["layout"] = source.layout_path;
  doc["occlusion"] = e.occlusion_used;
  doc["points"] = r.points;
  doc["uncovered"] = r.uncovered;
  doc["sum_n"] = r.sum_n;
  doc["min_n"] = r.min_n;
  doc["mean_n"] = r.mean_n;
  doc["k"] = r.k;
  doc["k_covered"] = r.k_covered;
  doc["all_k_covered"] = e.all_k_covered();
  doc["n_histogram"] = Histogram(r.n);
  doc["out_of_bounds"] = e.out_of_bounds;
  if (e.volume) {
    const VolumeEvaluation& v = *e.volume;
    doc["volume"] = {{"step_m", e.roi.step_m},
                     {"cells", v.cells.cells},
                     {"certified", v.cells.covered},
                     {"uncertain", v.cells.uncertain},
                     {"uncovered", v.cells.uncovered},
                     {"fine_points", v.fine_points},
                     {"fine_uncovered", v.fine_uncovered},
                     {"shifted_points", v.shifted_points},
                     {"shifted_uncovered", v.shifted_uncovered},
                     {"all_certified", v.cells.covered == v.cells.cells}};
  }
  nlohmann::ordered_json cameras = nlohmann::ordered_json::array();
  for (size_t i = 0; i < layout.cameras.size() && i < r.per_camera_visible.size(); ++i) {
    nlohmann::ordered_json c;
    c["id"] = layout.cameras[i].id;
    c["rail"] = layout.cameras[i].rail
                    ? nlohmann::ordered_json(layout.cameras[i].rail->rail_id)
                    : nlohmann::ordered_json(nullptr);
    if (layout.cameras[i].surface) c["surface"] = layout.cameras[i].surface->surface_id;
    c["visible"] = r.per_camera_visible[i];
    c["share"] = r.per_camera_share[i];
    cameras.push_back(std::move(c));
  }
  doc["cameras"] = std::move(cameras);
  return doc.dump(2) + "\n";
}

}  // namespace vantage::report

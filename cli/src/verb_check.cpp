// `vantage check SCENE LAYOUT`: the coverage of a layout in its scene, as a text
// table or JSON, optionally with a heat map; exit 0 when every point is
// k-covered (with --volume: every cell certified), 1 when not.

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "checks.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/layout/layout_io.hpp"
#include "vantage/report/coverage_map.hpp"
#include "vantage/report/evaluate.hpp"
#include "verbs.hpp"

namespace vantage::cli {
namespace {

struct CheckArgs {
  std::string scene_path;
  std::string layout_path;
  std::string map_path;
  bool json = false;
  int k = 0;  // 0 = the scene's
  bool no_occlusion = false;
  bool volume = false;
};

int RunCheck(const CheckArgs& a) {
  // Refuse a bad picture name before any work.
  if (!a.map_path.empty() && !report::ImageFormatForPath(a.map_path))
    throw vantage::InputError(a.map_path, 0, "--map",
                              "unsupported image type (expected .png, .svg or .pdf)");
  const geometry::Scene scene = geometry::LoadScene(a.scene_path);
  const layout::Layout layout = layout::LoadLayout(a.layout_path, &scene);
  report::EvaluateOptions options;
  options.k = a.k;
  options.occlusion = !a.no_occlusion;
  options.volume = a.volume;
  const report::Evaluation evaluation = report::EvaluateLayout(scene, layout, options);
  const report::ReportSource source{a.scene_path, a.layout_path};

  if (!a.map_path.empty()) {
    const coverage::CoverageReport& r = evaluation.report;
    report::HeatMapOptions map;
    map.k = r.k;
    map.title = (scene.name.empty() ? a.scene_path : scene.name) + " - " + a.layout_path;
    char subtitle[256];
    std::snprintf(
        subtitle, sizeof subtitle,
        "%zu cameras, %zu points, %zu uncovered, k=%d covered %zu, min n %d, mean "
        "n %.2f, occlusion %s",
        layout.cameras.size(), r.points, r.uncovered, r.k, r.k_covered, r.min_n, r.mean_n,
        evaluation.occlusion_used ? "on" : "off");
    map.subtitle = subtitle;
    if (evaluation.volume) {
      const coverage::VolumeCounts& v = evaluation.volume->cells;
      std::snprintf(subtitle, sizeof subtitle,
                    "\nvolume: %zu cells certified, %zu uncertain (X), %zu uncovered",
                    v.covered, v.uncertain, v.uncovered);
      map.subtitle += subtitle;
      map.uncertain = evaluation.volume->uncertain;
    }
    report::WriteHeatMap(a.map_path, scene, evaluation.roi, r.n, layout, map);
  }
  std::cout << (a.json ? report::FormatReportJson(evaluation, layout, source)
                       : report::FormatReportText(evaluation, layout, source));
  return evaluation.complete() ? kExitOk : kExitNotMet;
}

}  // namespace

Verb AddCheckVerb(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Coverage of a layout: uncovered points, sum/min/mean n, k-coverage, per-camera "
      "share (exit 0 when every point is k-covered, 1 when not, 2 on bad input)");
  cmd->add_option("SCENE", args->scene_path, "scene file (YAML)")->required();
  cmd->add_option("LAYOUT", args->layout_path,
                  "layout file (JSON, docs/layout-format.md)")
      ->required();
  cmd->add_flag("--json", args->json, "print the report as JSON");
  cmd->add_option(
         "--map", args->map_path,
         "write a top-view heat map of n (min over heights) to FILE (.png, .svg, "
         ".pdf)")
      ->type_name("FILE");
  cmd->add_option("--k", args->k,
                  "required coverage (default: the scene's requirements.k)")
      ->check(Positive());
  cmd->add_flag("--no-occlusion", args->no_occlusion,
                "FOV test only, even when the scene asks for occlusion");
  cmd->add_flag("--volume", args->volume,
                "certify the volume, not only the samples: each point's cell (the cube "
                "of one grid step) covered in full by one camera (docs/coverage.md); "
                "reports covered, uncertain and uncovered cells and the 2x finer and "
                "half-cell-shifted grids; exit 0 only when every cell is certified");
  return {cmd, [args] { return RunCheck(*args); }};
}

}  // namespace vantage::cli

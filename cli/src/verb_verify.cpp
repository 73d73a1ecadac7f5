// `vantage verify SCENE LAYOUT ASBUILT`: compares the measured (as-built) camera
// poses with the plan against the placement tolerances, says how to correct each
// camera that is off, and recomputes the coverage with the measured poses. Exit
// 0 when every camera passes and the coverage is complete, 1 otherwise, 2 on
// bad input.

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "checks.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/asbuilt.hpp"
#include "vantage/layout/layout_io.hpp"
#include "vantage/report/verify.hpp"
#include "verbs.hpp"

namespace vantage::cli {
namespace {

struct VerifyArgs {
  std::string scene_path;
  std::string layout_path;
  std::string asbuilt_path;
  bool json = false;
  std::optional<double> angle_deg;
  std::optional<double> roll_deg;
  std::optional<double> translation_m;
  bool no_occlusion = false;
  size_t max_regions = 20;
  bool volume = false;
};

int RunVerify(const VerifyArgs& a) {
  const geometry::Scene scene = geometry::LoadScene(a.scene_path);
  const layout::Layout layout = layout::LoadLayout(a.layout_path, &scene);
  const layout::AsBuilt as_built = layout::LoadAsBuilt(a.asbuilt_path);
  report::VerifyOptions options;
  if (a.angle_deg || a.roll_deg || a.translation_m) {
    geometry::Tolerances t = scene.camera.tolerances;
    if (a.angle_deg) t.angle_rad = geometry::DegToRad(*a.angle_deg);
    if (a.roll_deg) t.roll_rad = geometry::DegToRad(*a.roll_deg);
    if (a.translation_m) t.translation_m = *a.translation_m;
    options.tolerances = t;
  }
  options.occlusion = !a.no_occlusion;
  options.max_regions = a.max_regions;
  options.volume = a.volume;
  if (const std::string why = options.validate(); !why.empty())
    throw vantage::InputError("vantage verify", 0, "tolerances", why);
  const report::VerifyReport report = report::Verify(scene, layout, as_built, options);
  std::cout << (a.json ? report::VerifyReportToJson(report)
                       : report::FormatVerifyReport(report));
  return report.exit_code() == 0 ? kExitOk : kExitNotMet;
}

}  // namespace

Verb AddVerifyVerb(CLI::App& app) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand("verify",
                                     "As-built check: deviation of each measured camera "
                                     "from the plan (PASS/ADJUST, with "
                                     "corrections) and the coverage with the measured "
                                     "poses, full and reduced FOV (exit 0 "
                                     "all pass and complete, 1 not, 2 bad input)");
  cmd->add_option("SCENE", args->scene_path, "scene file (YAML)")->required();
  cmd->add_option("LAYOUT", args->layout_path, "planned layout (JSON)")->required();
  cmd->add_option("ASBUILT", args->asbuilt_path,
                  "measured poses (YAML or JSON, docs/asbuilt-format.md)")
      ->required();
  cmd->add_flag("--json", args->json, "print the report as JSON");
  cmd->add_option("--angle-tol-deg", args->angle_deg,
                  "yaw/pitch tolerance (default: the scene camera's)")
      ->check(NonNegative());
  cmd->add_option("--roll-tol-deg", args->roll_deg,
                  "extra roll tolerance on top of the angle one (default: the scene's)")
      ->check(NonNegative());
  cmd->add_option("--translation-tol-m", args->translation_m,
                  "position tolerance, m (default: the scene's)")
      ->check(NonNegative());
  cmd->add_flag("--no-occlusion", args->no_occlusion,
                "coverage by the FOV test only, even when the scene asks for occlusion");
  cmd->add_flag("--volume", args->volume,
                "also certify the volume with the as-built poses: each point's cell "
                "covered in full by one camera (docs/coverage.md); coverage is then "
                "complete only when every cell is certified with the full FOV");
  cmd->add_option("--max-regions", args->max_regions,
                  "uncovered regions listed (default 20)")
      ->check(Positive());
  return {cmd, [args] { return RunVerify(*args); }};
}

}  // namespace vantage::cli

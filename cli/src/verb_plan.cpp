// `vantage plan SCENE -o LAYOUT`: fewest cameras covering the region of interest
// (or the face elements), with a proven lower bound; writes the layout file
// atomically and prints a summary (text or JSON). Exit 0 when every required
// element is covered, 1 when the plan is incomplete (uncoverable elements, or
// stopped before any complete layout existed), 2 on bad input.

#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "checks.hpp"
#include "progress.hpp"
#include "signals.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/face.hpp"
#include "vantage/coverage/report.hpp"
#include "vantage/coverage/volume.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/layout_io.hpp"
#include "vantage/limits.hpp"
#include "vantage/planning/candidates.hpp"
#include "vantage/planning/paper_pso.hpp"
#include "vantage/planning/scale_planner.hpp"
#include "vantage/planning/set_cover_planner.hpp"
#include "verbs.hpp"

namespace vantage::cli {
namespace {

using geometry::DegToRad;
using geometry::RadToDeg;

// The library's defaults: the arguments start from them and the help text
// prints them (--seed: PaperOptions has the same default).
const planning::SetCoverPlanOptions kDefaults;

const char* FaceTestName(coverage::FaceFovTest test) {
  return test == coverage::FaceFovTest::kHorizontal ? "horizontal" : "3d";
}
const char* ObjectiveName(planning::RefineOptions::Objective objective) {
  return objective == planning::RefineOptions::Objective::kMinMargin ? "margin" : "sum-n";
}

struct PlanArgs {
  std::string scene_path;
  std::string output;
  std::string method = "setcover";
  uint64_t seed = kDefaults.seed;
  double time_limit_s = 0.0;  // 0 = none
  double s_step_m = kDefaults.grid.s_step_m;
  // Angles in degrees; the grid's are set only when given (so the default is
  // the library's value exactly, not a round trip through degrees).
  std::optional<double> pitch_step_deg;
  std::optional<double> yaw_step_deg;
  bool face = false;
  double face_step_deg = RadToDeg(kDefaults.face_direction_step_rad);  // 0 = the scene's
  double face_goal_distance_m = kDefaults.face_goal_distance_m;
  std::string face_test = FaceTestName(kDefaults.face_test);
  int k = kDefaults.k;
  std::string log_path;
  bool json = false;
  bool no_refine = !kDefaults.refine;
  std::string objective = ObjectiveName(kDefaults.refine_options.objective);
  bool no_bound = !kDefaults.continuous_bound;
  double ilp_time_limit_s = kDefaults.ilp_time_limit_s;
  double bound_time_limit_s = kDefaults.bound_time_limit_s;
  double bound_s_step_m = kDefaults.cells.s_step_m;  // 0 = the grid's steps
  double bound_pitch_step_deg = RadToDeg(kDefaults.cells.pitch_step_rad);
  double bound_yaw_step_deg = RadToDeg(kDefaults.cells.yaw_step_rad);
  int threads = kDefaults.threads;
  std::string memory_limit;  // empty = planning::DefaultMemoryLimitBytes()
  bool progress = false;     // force the progress line even when not a terminal
  bool no_progress = false;
  bool volume = false;  // elements are cells certified in full (coverage/volume.hpp)
};

// "4G", "512M", "1.5GiB", "800k", "123456789" (bytes); "0" = no limit.
size_t ParseMemorySize(const std::string& text) {
  auto bad = [&] {
    return vantage::InputError(
        "", 0, "--memory-limit",
        "must be a size like 4G, 512M or 0 for none (got " + text + ")");
  };
  size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw bad();
  }
  std::string unit = text.substr(used);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1.0;
  if (unit == "" || unit == "B")
    scale = 1.0;
  else if (unit == "K" || unit == "KB" || unit == "KIB")
    scale = 1024.0;
  else if (unit == "M" || unit == "MB" || unit == "MIB")
    scale = 1024.0 * 1024.0;
  else if (unit == "G" || unit == "GB" || unit == "GIB")
    scale = 1024.0 * 1024.0 * 1024.0;
  else if (unit == "T" || unit == "TB" || unit == "TIB")
    scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  else
    throw bad();
  const double bytes = value * scale;
  if (!std::isfinite(bytes) || bytes < 0.0 || bytes > 1e18) throw bad();
  return static_cast<size_t>(bytes);
}

std::string Format(const char* fmt, auto... args) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// `v` rounded to `decimals` places: what a summary field means by its precision.
double Rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

// The statement the continuous bound allows; empty when there is none.
std::string BoundStatement(const planning::PlanSummary& s, bool face) {
  if (s.continuous_lower_bound <= 0) return {};
  return Format(
      "no layout with fewer than %d cameras exists for this scene (on these %s, this "
      "camera model, rails and bounds)",
      s.continuous_lower_bound, face ? "face elements" : "ROI points");
}

void PrintText(const planning::PlanSummary& s, const PlanArgs& a, bool face) {
  std::cout << "method        " << s.method << (face ? " (face coverage)" : "") << "\n";
  std::cout << "status        " << planning::ToString(s.status) << "\n";
  std::cout << "cameras       " << s.cameras << "\n";
  if (s.lower_bound > 0) {
    std::cout << "lower bound   " << s.lower_bound << " (candidate grid)";
    if (s.optimal_for_grid) std::cout << ": the count is optimal for this candidate grid";
    std::cout << "\n";
    std::cout << "gap           " << (s.cameras - s.lower_bound) << "\n";
  } else {
    std::cout << "lower bound   none\n";
  }
  if (s.continuous_lower_bound > 0) {
    std::cout << "cont. bound   " << s.continuous_lower_bound
              << " (any state on the rails)\n";
    std::cout << "cont. gap     " << (s.cameras - s.continuous_lower_bound) << "\n";
  }
  std::cout << "elements      " << s.elements << (face ? " face elements" : " points")
            << "\n";
  std::cout << "uncovered     " << s.uncovered << " (exact re-check)\n";
  if (s.uncoverable > 0)
    std::cout << "uncoverable   " << s.uncoverable << " (no candidate can cover them)\n";
  std::cout << "sum n         " << s.sum_n << "\n";
  if (!face)
    std::cout << Format("min margin    %.4f m (%.2f deg at the binding point's depth)\n",
                        s.min_margin_m, s.min_margin_deg);
  std::cout << Format("seconds       %.2f\n", s.seconds);
  std::cout << "layout        " << a.output << "\n";
  for (const std::string& note : s.notes) std::cout << "note          " << note << "\n";
  if (std::string b = BoundStatement(s, face); !b.empty()) std::cout << b << "\n";
}

void PrintJson(const planning::PlanSummary& s, const PlanArgs& a, bool face) {
  nlohmann::ordered_json j;
  j["method"] = s.method;
  j["mode"] = face ? "face" : a.volume ? "volume" : "points";
  j["status"] = planning::ToString(s.status);
  j["cameras"] = s.cameras;
  j["lower_bound"] = s.lower_bound;
  j["continuous_lower_bound"] = s.continuous_lower_bound;
  j["gap"] = s.lower_bound > 0 ? s.cameras - s.lower_bound : -1;
  j["optimal_for_grid"] = s.optimal_for_grid;
  j["elements"] = s.elements;
  j["uncovered"] = s.uncovered;
  j["uncoverable"] = s.uncoverable;
  j["sum_n"] = s.sum_n;
  j["min_margin_m"] = Rounded(s.min_margin_m, 6);
  j["min_margin_deg"] = Rounded(s.min_margin_deg, 4);
  j["seconds"] = Rounded(s.seconds, 3);
  j["memory_estimate_mib"] =
      Rounded(static_cast<double>(s.memory_estimate_bytes) / (1 << 20), 1);
  j["seed"] = a.seed;
  j["layout"] = a.output;
  j["bound_statement"] = BoundStatement(s, face);
  j["notes"] = s.notes;
  // Paths are bytes: invalid UTF-8 is replaced (U+FFFD), not an exception.
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

// Appends progress events as JSON lines, one flushed line per event.
class ProgressLog {
 public:
  explicit ProgressLog(const std::string& path) {
    if (path.empty()) return;
    file_.open(path, std::ios::out | std::ios::trunc);
    if (!file_) throw vantage::InputError(path, 0, "--log", "cannot open the log file");
  }
  void Write(const layout::Progress& p) {
    if (!file_.is_open()) return;
    const nlohmann::ordered_json j = {
        {"phase", p.phase},
        {"cameras", p.cameras},
        {"uncovered", p.uncovered},
        {"lower_bound", p.lower_bound},
        {"fraction", p.fraction},
        {"elapsed_s", p.elapsed_s},
        // Process CPU time over all threads: phase costs that a loaded machine's
        // wall clock hides.
        {"cpu_s", static_cast<double>(std::clock()) / CLOCKS_PER_SEC}};
    file_ << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    file_.flush();  // readable while the run goes on (tail -f, a watching test)
  }

 private:
  std::ofstream file_;
};

// docs/layout-format.md: `scene` is relative to the layout file, so the pair
// stays valid when the folder moves (absolute when no relative path exists).
std::string SceneRelativeToLayout(const std::string& scene_path,
                                  const std::string& layout_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path scene_abs = fs::absolute(scene_path, ec).lexically_normal();
  const fs::path out_dir = fs::absolute(layout_path, ec).parent_path().lexically_normal();
  const fs::path rel = scene_abs.lexically_relative(out_dir);
  return rel.empty() ? scene_abs.string() : rel.string();
}

// The volume figure of a sample plan (--objective margin): cells of the layout
// certified in full (coverage/volume.hpp), as `vantage check --volume` counts.
std::string VolumeNote(const geometry::Scene& scene, const coverage::CoverageOptions& co,
                       const layout::Layout& layout, int k) {
  try {
    const coverage::CoverageEngine cells = coverage::MakeVolumeEngine(scene, co);
    const size_t n = cells.roi().size();
    const size_t certified =
        coverage::AtLeastK(cells.VisibleMany(layout.Poses()), n, k).Count();
    return Format(
        "volume: %zu of %zu cells certified in full (the margin is of the "
        "samples; plan --volume certifies every cell)",
        certified, n);
  } catch (const vantage::InputError& e) {
    return std::string("volume: not certifiable: ") + e.what();
  }
}

// Face mode keeps one bitset over every face element per candidate: refuse up
// front, naming the step that sets the count, when they cannot fit the budget.
void CheckFaceMemory(const geometry::Scene& scene, const coverage::CoverageEngine& engine,
                     const planning::SetCoverPlanOptions& o, bool step_from_cli) {
  const double step = o.face_direction_step_rad > 0.0
                          ? o.face_direction_step_rad
                          : scene.requirements.face.direction_step_rad;
  planning::CandidateGridOptions grid = o.grid;
  if (o.face_test == coverage::FaceFovTest::kHorizontal) grid.single_pitch = true;
  const double elements =
      static_cast<double>(coverage::CountFaceElements(engine.roi(), step));
  const double candidates = static_cast<double>(planning::CountCandidates(scene, grid));
  const double bytes =
      elements * (candidates / 8.0 + static_cast<double>(kFaceElementBytes));
  if (o.memory_limit_bytes == 0 || bytes <= static_cast<double>(o.memory_limit_bytes))
    return;
  throw vantage::InputError(
      step_from_cli ? "" : scene.source_path, 0,
      step_from_cli ? "--face-step" : "requirements.face.direction_step_deg",
      Format("%g deg gives %.4g face elements x %.4g candidates, about %s, over the "
             "memory limit of %s: use a coarser step (or raise --memory-limit)",
             RadToDeg(step), elements, candidates, FormatBytes(bytes).c_str(),
             FormatBytes(static_cast<double>(o.memory_limit_bytes)).c_str()));
}

int RunPlan(const PlanArgs& a) {
  if (a.method != "setcover" && a.method != "paper")
    throw vantage::InputError(
        "", 0, "--method",
        "unknown method (got " + a.method + ", expected setcover or paper)");
  if (a.face_test != "3d" && a.face_test != "horizontal")
    throw vantage::InputError(
        "", 0, "--face-test",
        "unknown test (got " + a.face_test + ", expected 3d or horizontal)");
  if (a.method == "paper" && a.face)
    throw vantage::InputError("", 0, "--face", "face mode is only for --method setcover");
  if (a.time_limit_s < 0.0 || !std::isfinite(a.time_limit_s))
    throw vantage::InputError("", 0, "--time-limit", "must be >= 0 seconds");

  // One budget for the planner and every size check of the inputs.
  const size_t memory_limit = a.memory_limit.empty() ? planning::DefaultMemoryLimitBytes()
                                                     : ParseMemorySize(a.memory_limit);
  SetMemoryBudgetBytes(memory_limit);
  const geometry::Scene scene = geometry::LoadScene(a.scene_path);
  const bool face = a.face || scene.requirements.face.enabled;
  if (a.volume && face)
    throw vantage::InputError(a.scene_path, 0, "--volume",
                              "volume coverage is not for face mode (--face or the "
                              "scene's requirements.face)");
  coverage::CoverageOptions co;
  co.threads = a.threads;
  const coverage::CoverageEngine engine =
      a.volume ? coverage::MakeVolumeEngine(scene, co) : coverage::MakeEngine(scene, co);

  std::unique_ptr<layout::StopToken> stop =
      a.time_limit_s > 0.0
          ? std::make_unique<layout::StopToken>(
                std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(a.time_limit_s)))
          : std::make_unique<layout::StopToken>();
  ScopedStopOnSigint sigint(stop.get());
  ProgressLine line(!a.no_progress && (a.progress || ProgressLine::StderrIsTerminal()));
  ProgressLog log(a.method == "setcover" ? a.log_path : std::string());
  const layout::ProgressSink sink = [&](const layout::Progress& p) {
    line.Update(p);
    log.Write(p);
  };

  planning::PlanSummary summary;
  if (a.method == "paper") {
    planning::PaperOptions po;
    po.seed = a.seed;
    po.threads = a.threads;
    po.log_path = a.log_path;
    if (std::string e = po.validate(); !e.empty())
      throw vantage::InputError("", 0, "paper options", e);
    summary = planning::PlanPaper(scene, engine, po, *stop, sink);
  } else {
    planning::SetCoverPlanOptions o;
    o.grid.s_step_m = a.s_step_m;
    if (a.pitch_step_deg) o.grid.pitch_step_rad = DegToRad(*a.pitch_step_deg);
    if (a.yaw_step_deg) o.grid.yaw_step_rad = DegToRad(*a.yaw_step_deg);
    if (a.face) o.face = true;
    o.face_direction_step_rad = DegToRad(a.face_step_deg);
    o.face_goal_distance_m = a.face_goal_distance_m;
    o.face_test = a.face_test == "horizontal" ? coverage::FaceFovTest::kHorizontal
                                              : coverage::FaceFovTest::kFov3d;
    o.k = a.k;
    o.seed = a.seed;
    o.ilp_time_limit_s = a.ilp_time_limit_s;
    o.bound_time_limit_s = a.bound_time_limit_s;
    o.cells.s_step_m = a.bound_s_step_m;
    o.cells.pitch_step_rad = DegToRad(a.bound_pitch_step_deg);
    o.cells.yaw_step_rad = DegToRad(a.bound_yaw_step_deg);
    o.continuous_bound = !a.no_bound;
    o.refine = !a.no_refine;
    o.refine_options.objective = a.objective == "margin"
                                     ? planning::RefineOptions::Objective::kMinMargin
                                     : planning::RefineOptions::Objective::kSumN;
    o.threads = a.threads;
    o.memory_limit_bytes = memory_limit;
    if (std::string e = o.validate(); !e.empty())
      throw vantage::InputError("", 0, "plan options", e);
    // Checkpoints: each better grid cover is written (atomically) to the output
    // at once, so a killed run still leaves its best complete layout.
    const layout::LayoutSink checkpoint = [&](const layout::Layout& cover) {
      layout::Layout saved = cover;
      saved.scene = SceneRelativeToLayout(a.scene_path, a.output);
      layout::SaveLayout(saved, a.output);
    };
    if (face) CheckFaceMemory(scene, engine, o, a.face_step_deg > 0.0);
    try {
      summary = planning::PlanSetCover(scene, engine, o, *stop, sink, checkpoint);
    } catch (const planning::MemoryLimitError& e) {
      line.Finish();
      throw vantage::InputError("", 0, "--memory-limit", e.what());
    }
  }
  line.Finish();
  if (a.volume)
    summary.notes.push_back(
        "volume: the elements are the points' cells, each covered in full by one "
        "camera (docs/coverage.md); the margin is beyond each cell's ball");
  else if (!face && a.objective == "margin" && !summary.layout.cameras.empty())
    summary.notes.push_back(
        VolumeNote(scene, co, summary.layout, a.k > 0 ? a.k : scene.requirements.k));

  const auto print = [&] {
    if (a.json)
      PrintJson(summary, a, face);
    else
      PrintText(summary, a, face);
  };
  // Only a layout that has cameras is written (a stop before the first complete
  // cover leaves the old file alone).
  if (summary.layout.cameras.empty() && summary.elements > 0 &&
      summary.uncoverable < summary.elements) {
    std::cerr << "vantage plan: no layout found (" << planning::ToString(summary.status)
              << "); nothing written\n";
    print();
    return kExitNotMet;
  }
  summary.layout.scene = SceneRelativeToLayout(a.scene_path, a.output);
  layout::SaveLayout(summary.layout, a.output);
  print();
  return summary.uncovered == 0 && summary.uncoverable == 0 ? kExitOk : kExitNotMet;
}

}  // namespace

Verb AddPlanVerb(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Fewest cameras covering the region of interest (or the face elements), with a "
      "proven lower bound; writes the layout file (exit 0 full coverage, 1 incomplete, 2 "
      "bad input)");
  cmd->add_option("SCENE", a->scene_path, "scene file (YAML)")->required();
  cmd->add_option("-o,--output", a->output, "layout file to write (JSON)")->required();
  cmd->add_option("--method", a->method,
                  "setcover (candidate grid + exact ILP + bounds, default) or paper (the "
                  "paper's incremental PSO)");
  cmd->add_option("--seed", a->seed, "seed of every stochastic step")
      ->capture_default_str();
  cmd->add_option("--time-limit", a->time_limit_s,
                  "stop after S seconds and keep the best complete layout (0 = none)")
      ->check(NonNegative());
  cmd->add_option(
         "--s-step", a->s_step_m,
         Format("candidate grid step along the rails, m (%g)", kDefaults.grid.s_step_m))
      ->check(Positive());
  cmd->add_option("--pitch-step", a->pitch_step_deg,
                  Format("candidate pitch step, deg (%g)",
                         RadToDeg(kDefaults.grid.pitch_step_rad)))
      ->check(Positive());
  cmd->add_option(
         "--yaw-step", a->yaw_step_deg,
         Format("candidate yaw step, deg (%g)", RadToDeg(kDefaults.grid.yaw_step_rad)))
      ->check(Positive());
  cmd->add_flag("--face", a->face,
                "face coverage: every (point, direction) pair (paper eqs. 6-8)");
  cmd->add_option("--face-step", a->face_step_deg,
                  "face direction step, deg (default: the scene's)")
      ->check(Positive());
  cmd->add_option("--face-goal-distance", a->face_goal_distance_m,
                  Format("face mode: only directions whose quadrotor goal this far ahead "
                         "of the face stays over the ROI, m (%g, the paper's; 0 = every "
                         "direction)",
                         kDefaults.face_goal_distance_m))
      ->check(NonNegative());
  cmd->add_option("--face-test", a->face_test,
                  "3d (face inside the 3-D FOV) or horizontal (the paper's test)")
      ->capture_default_str();
  cmd->add_option("--k", a->k, "required coverage (default: the scene's requirements.k)")
      ->check(AtLeast(1));
  cmd->add_option("--log", a->log_path, "write progress events as JSON lines to FILE")
      ->type_name("FILE");
  cmd->add_flag("--json", a->json, "print the summary as JSON");
  cmd->add_flag("--no-refine", a->no_refine, "skip the continuous refinement");
  cmd->add_option("--objective", a->objective,
                  "what the refinement maximises: sum-n (cameras per point) or margin "
                  "(the smallest margin inside the reduced FOV: extra mounting error the "
                  "layout tolerates)")
      ->check(CLI::IsMember({"sum-n", "margin"}))
      ->capture_default_str();
  cmd->add_flag("--no-bound", a->no_bound, "skip the continuous lower bound");
  cmd->add_option(
         "--ilp-time-limit", a->ilp_time_limit_s,
         Format("budget of the grid selection (local search, ILP and its bound), "
                "s (%g); it stops earlier when the count meets the bound or "
                "stops improving",
                kDefaults.ilp_time_limit_s))
      ->check(Positive());
  cmd->add_option("--bound-time-limit", a->bound_time_limit_s,
                  Format("budget of the continuous bound's ILP, s (%g)",
                         kDefaults.bound_time_limit_s))
      ->check(Positive());
  cmd->add_option("--bound-s-step", a->bound_s_step_m,
                  "state cells of the continuous bound: s step, m (default: --s-step)")
      ->check(Positive());
  cmd->add_option(
         "--bound-pitch-step", a->bound_pitch_step_deg,
         "state cells of the continuous bound: pitch step, deg (default: --pitch-step)")
      ->check(Positive());
  cmd->add_option(
         "--bound-yaw-step", a->bound_yaw_step_deg,
         "state cells of the continuous bound: yaw step, deg (default: --yaw-step)")
      ->check(Positive());
  cmd->add_option("--memory-limit", a->memory_limit,
                  "memory the plan may use, e.g. 4G or 512M (default: half the machine's "
                  "RAM; 0 = no limit); the planner refuses up front, saying what it "
                  "needs, rather than run out")
      ->type_name("SIZE");
  cmd->add_option("--threads", a->threads,
                  Format("worker threads (0 = all cores, at most %d)", kMaxThreads))
      ->check(Between(0, kMaxThreads));
  cmd->add_flag("--volume", a->volume,
                "cover the volume, not only the samples: every point's cell (the cube of "
                "one grid step) covered in full by one camera (docs/coverage.md), as "
                "`vantage check --volume` certifies it");
  cmd->add_flag("--progress", a->progress,
                "show the progress line even when not a terminal");
  cmd->add_flag("--no-progress", a->no_progress, "never show the progress line");
  return {cmd, [a] { return RunPlan(*a); }};
}

}  // namespace vantage::cli

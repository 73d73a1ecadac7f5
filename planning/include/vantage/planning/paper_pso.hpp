#pragma once
// The camera placement algorithm of paper 001 ("Camera placement optimization
// algorithm"), faithfully, on pagmo2's generational PSO (pagmo::pso_gen) with a
// batch evaluator so one swarm uses every core:
//
//   loop until no point is uncovered (seen by < k cameras; k = 1 in the paper;
//   for k > 1 the objective is the coverage deficit of objectives.hpp):
//     add:      PSO over the new camera's state (s, pitch, yaw) in the scene's
//               limits, minimising the uncovered count (eq. 3) with the
//               existing cameras fixed;
//     readjust: PSO over all cameras' states jointly, each inside its box
//               (+-readjust_s_m, +-readjust_pitch, +-readjust_yaw, truncated
//               to the limits), kept only if it lowers the uncovered count;
//   final:      camera by camera inside its box, maximise sum n(P) (eq. 4)
//               keeping full coverage; passes until a pass improves nothing.
//
// The objective values are integer counts and the PSO works on them directly, as
// the paper did. Camera states and the multi-rail convention: objectives.hpp.
// Paper Table 1 (its PSO parameters) is not in the text: the defaults below are
// pagmo's canonical constriction PSO (Clerc & Kennedy) with a ring topology.
//
// Determinism: every PSO call gets a seed derived from `seed` and the call's
// index; evaluations are pure functions of the state, so the thread count does not
// change the result: same scene, engine and options => bitwise the same layout.

#include <cstdint>
#include <string>
#include <vector>

#include "vantage/coverage/engine.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/layout/layout.hpp"
#include "vantage/planning/planner.hpp"

namespace vantage::planning {

// Parameters of pagmo::pso_gen (see its documentation); defaults are pagmo's. The
// *memory* flag is always on: a call evolves one generation at a time (to poll
// the stop token) keeping velocities and particle memories.
struct PsoSettings {
  double omega = 0.7298;      // constriction coefficient (variant 5), in [0, 1]
  double eta1 = 2.05;         // cognitive acceleration, in [0, 4]
  double eta2 = 2.05;         // social acceleration, in [0, 4]
  double max_vel = 0.5;       // max velocity as a fraction of the box width, (0, 1]
  unsigned variant = 5;       // 1..6; 5 = canonical constriction PSO
  unsigned neighb_type = 2;   // 1 gbest, 2 lbest ring, 3 von Neumann, 4 adaptive random
  unsigned neighb_param = 4;  // ring in/out degree (types 2 and 4)
  std::string validate() const;
};

// The final step's settings (also used by RefineLayout).
struct FinalStepOptions {
  int swarm_size = 24;        // particles per one-camera PSO
  int generations = 30;       // per camera and pass
  int max_passes = 20;        // safety cap on the passes (the paper: until no gain)
  int stall_generations = 0;  // > 0: a PSO call ends after this many generations
                              // without improvement; 0 = run all generations
  uint64_t seed = 1;
  PsoSettings pso;
  int threads = 0;       // TBB threads for the swarm's batch evaluation, 0 = all
  std::string log_path;  // JSON lines appended per PSO call; empty = none
  std::string validate() const;
};

struct PaperOptions {
  // Settings tuned on the seed lab (docs/performance.md: a whole run's cost,
  // final step included, and its camera counts); pyswarm's defaults are 100
  // particles and 100 iterations; the readjust step gains most from more
  // generations.
  int swarm_size = 100;            // particles of the add and readjust swarms
  int generations = 200;           // add step
  int readjust_generations = 600;  // readjust step
  uint64_t seed = 1;
  int max_cameras = 20;       // safety cap: stop (kIncomplete) beyond this
  int stall_generations = 0;  // > 0: an add/readjust PSO call ends after this
                              // many generations without improvement
  int add_retries = 2;        // an add step that covers nothing new is retried
                              // with a new seed this many times, then kIncomplete
  bool final_step = true;
  FinalStepOptions final;  // swarm, generations, passes and pso; its seed,
                           // threads and log_path are ignored (the run's are used)
  PsoSettings pso;
  int threads = 0;       // TBB threads for the swarm's batch evaluation, 0 = all
  std::string log_path;  // JSON lines, one per PSO call; the file is truncated
                         // at the start of the run; empty = no log
  std::string validate() const;
};

// Runs the paper's algorithm on the scene's rails. `engine` must be the scene's
// coverage engine (coverage::MakeEngine(scene)); k = scene.requirements.k.
// Returns kComplete with a layout covering every point (re-checked with
// engine.VisibleMany), kIncomplete when max_cameras or the add retries ran out,
// kStopped when `stop` fired: the layout is then the last complete step's (a stop
// in an add step drops that camera; in readjust/final the best layout found so
// far). Throws std::invalid_argument when options.validate() fails, the scene
// has no rails or has mounting surfaces (not in its state space). Log lines:
// {"phase", "call", "cameras", "uncovered", "sum_n",
// "evaluations", "generations", "seconds", "seed"} ("uncovered" is the coverage
// deficit of objectives.hpp: the uncovered count for k = 1).
PlanSummary PlanPaper(const geometry::Scene& scene,
                      const coverage::CoverageEngine& engine, const PaperOptions& options,
                      const StopToken& stop, const ProgressSink& progress = {});

// The paper's final step alone on an existing layout: rail cameras (with a rail
// placement) move inside their boxes, free-standing ones stay fixed. A move is
// taken only if every point keeps n >= k and sum n(P) rises, so coverage is never
// lost and sum n never falls. If the input leaves points uncovered the layout is
// returned unchanged with status kIncomplete. Log lines are appended. Throws
// std::invalid_argument when options.validate() fails or a camera's rail id is
// not in the scene.
PlanSummary PaperFinalStep(const geometry::Scene& scene,
                           const coverage::CoverageEngine& engine, const Layout& layout,
                           const FinalStepOptions& options, const StopToken& stop,
                           const ProgressSink& progress = {});

}  // namespace vantage::planning

#pragma once
// Candidate camera states on a grid along the scene's rails and over its mounting
// surfaces, and their coverage sets (computed once, in parallel) for the
// set-cover planner.
//
// Grid, per rail: s = 0, ds, 2 ds, ... plus the rail's end (open rails; closed
// rails wrap and have no end sample), plus every interior vertex (where the
// corner-bisector yaw reference applies, Rail::BaseYawAt); per surface: the
// (u, v) grid of geometry::SurfaceGrid at the surface's spacing_m. Pitch and yaw
// offset evenly spaced over the rail's or surface's own bounds
// (Scene::RailBounds / SurfaceBounds) with both limits included and spacing <=
// the requested step. Units: m and rad.

#include <cstddef>
#include <string>
#include <vector>

#include "vantage/coverage/bitset.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/face.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/geometry/rail.hpp"
#include "vantage/geometry/scene.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/planning/planner.hpp"

namespace vantage::planning {

struct CandidateGridOptions {
  double s_step_m = 0.1;  // m along each rail
  double pitch_step_rad = geometry::DegToRad(5.0);
  double yaw_step_rad = geometry::DegToRad(5.0);
  bool include_vertices = true;  // add s at every interior rail vertex
  // Only one pitch (the middle of the bounds): for tests where pitch does not
  // matter (the paper's horizontal face test).
  bool single_pitch = false;
  std::string validate() const;  // empty = OK
};

struct Candidate {
  int rail = 0;               // index into scene.rails (a rail candidate)
  geometry::RailState state;  // s (m), pitch, yaw_offset (rad)
  int surface = -1;           // index into scene.surfaces; -1 = a rail candidate
  geometry::SurfaceState surface_state;  // u, v (m), pitch, yaw_offset (rad)
};

// Evenly spaced samples over [lo, hi], both ends included, spacing <= step
// (a single sample when hi - lo <= 1e-12). Precondition: step > 0, hi >= lo.
std::vector<double> AxisSamples(double lo, double hi, double step);

// s samples of one rail (see the file comment), ascending.
std::vector<double> RailSSamples(const geometry::Rail& rail, double s_step_m,
                                 bool include_vertices);

// Every candidate: rails in scene order, then s, pitch, yaw ascending, then
// surfaces in scene order, then u, v, pitch, yaw ascending (the order is part of
// the determinism contract: greedy and ILP ties go to lower indices).
// Throws std::invalid_argument when options.validate() fails or there are no
// rails.
std::vector<Candidate> MakeCandidates(const geometry::Scene& scene,
                                      const CandidateGridOptions& options);

// How many candidates MakeCandidates would make (before making any: for
// memory estimates; an upper bound when samples coincide). Saturates at
// SIZE_MAX instead of overflowing.
size_t CountCandidates(const geometry::Scene& scene, const CandidateGridOptions& options);

geometry::Pose CandidatePose(const geometry::Scene& scene, const Candidate& candidate);
// The candidate as a layout camera (rail or surface placement) with id `id`.
layout::PlacedCamera CandidateCamera(const geometry::Scene& scene,
                                     const Candidate& candidate, std::string id);
// A layout of candidates[j] for j in `chosen`, ids cam1, cam2, ... in order
// (as LayoutFromRailStates).
Layout LayoutFromCandidates(const geometry::Scene& scene,
                            const std::vector<Candidate>& candidates,
                            const std::vector<int>& chosen);
std::vector<geometry::Pose> CandidatePoses(const geometry::Scene& scene,
                                           const std::vector<Candidate>& candidates);

// engine.Visible of every pose (occlusion included), in chunks so that `stop`
// is honoured and `progress` (phase "candidates", fraction done) is called
// between chunks from the calling thread. Returns fewer sets than poses only
// when stopped (the caller must then not use them). Parallel (the engine's
// VisibleMany).
std::vector<coverage::Bitset> CandidateVisibility(
    const coverage::CoverageEngine& engine, const std::vector<geometry::Pose>& poses,
    const StopToken* stop = nullptr, const ProgressSink& progress = nullptr);

// coverage::FaceVisible of every pose, parallel over poses (TBB, `threads`: 0 =
// all), same stop/progress contract (phase "candidates").
std::vector<coverage::Bitset> CandidateFaceVisibility(
    const coverage::FaceElements& elements, const std::vector<geometry::Pose>& poses,
    const geometry::FovLimits& fov, double max_angle_rad,
    const coverage::RayCaster* occluder, coverage::FaceFovTest test, int threads = 0,
    const StopToken* stop = nullptr, const ProgressSink& progress = nullptr);

}  // namespace vantage::planning

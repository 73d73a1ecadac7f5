// `vantage scene init --floor "x,y x,y ..." --ceiling H [-o scene.yaml]`: writes
// a commented starter scene (room shell, one closed wall rail just below the
// ceiling, a from_room ROI, the paper's Kinect) that `validate` and `plan`
// accept as it is.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "vantage/errors.hpp"
#include "vantage/geometry/format.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/layout/atomic_file.hpp"
#include "verbs.hpp"

namespace vantage::cli {
namespace {

using geometry::Num;

// How far below the ceiling the wall rail runs, m.
constexpr double kRailBelowCeilingM = 0.1;

struct InitOptions {
  std::string floor;
  double ceiling_m = 0.0;
  std::string output = "scene.yaml";
  bool force = false;
};

// "x,y x,y ..." -> vertices; InputError at --floor on anything else.
std::vector<std::pair<double, double>> ParseFloor(const std::string& text) {
  std::vector<std::pair<double, double>> out;
  std::istringstream in(text);
  for (std::string token; in >> token;) {
    const auto comma = token.find(',');
    const auto bad = [&] {
      throw InputError(
          "", 0, "--floor",
          "expected vertices \"x,y x,y ...\" in metres (got \"" + token + "\")");
    };
    if (comma == std::string::npos) bad();
    const std::string xs = token.substr(0, comma), ys = token.substr(comma + 1);
    char* end = nullptr;
    const double x = std::strtod(xs.c_str(), &end);
    if (xs.empty() || *end != '\0' || !std::isfinite(x)) bad();
    const double y = std::strtod(ys.c_str(), &end);
    if (ys.empty() || *end != '\0' || !std::isfinite(y)) bad();
    out.emplace_back(x, y);
  }
  if (out.size() < 3)
    throw InputError(
        "", 0, "--floor",
        "a floor needs at least 3 vertices (got " + std::to_string(out.size()) + ")");
  return out;
}

std::string StarterScene(const InitOptions& o,
                         const std::vector<std::pair<double, double>>& floor) {
  double area2 = 0.0;
  for (size_t i = 0, n = floor.size(); i < n; ++i)
    area2 += floor[i].first * floor[(i + 1) % n].second -
             floor[(i + 1) % n].first * floor[i].second;
  std::string xy;
  for (const auto& [x, y] : floor)
    xy += (xy.empty() ? "[" : ", [") + Num(x, 10) + ", " + Num(y, 10) + "]";
  const double h = o.ceiling_m;
  const double z_lo = std::min(0.5, 0.25 * h), z_hi = std::min(2.0, 0.75 * h);
  const std::string name = std::filesystem::path(o.output).stem().string();
  std::ostringstream s;
  s << "# Starter scene written by `vantage scene init` (format: docs/scene-format.md).\n"
       "# Add obstacles under room.boxes / room.prisms / room.meshes, adjust the rail\n"
       "# and the ROI, then: vantage validate "
    << o.output << " && vantage plan " << o.output
    << "\n"
       "version: 1\n"
       "name: "
    << name
    << "\n"
       "units: {length: m, angle: deg}\n"
       "\n"
       "room:\n"
       "  # Walls along every floor edge from z = 0 to the ceiling; walls, floor and\n"
       "  # ceiling block the view. More floor polygons and holes: see the docs.\n"
       "  shell:\n"
       "    floor: ["
    << xy << "]\n    ceiling: " << Num(h, 10)
    << "\n"
       "\n"
       "rails:\n"
       "  # One closed rail along the walls, "
    << Num(kRailBelowCeilingM)
    << " m below the ceiling; cameras face into\n"
       "  # the room (`inward`: the floor was given "
    << (area2 > 0 ? "counter-clockwise" : "clockwise")
    << ").\n"
       "  - id: walls\n"
       "    vertices: ["
    << xy << "]\n    height: " << Num(h - kRailBelowCeilingM, 10)
    << "\n"
       "    closed: true\n"
       "    inward: "
    << (area2 > 0 ? "left" : "right")
    << "\n"
       "\n"
       "camera:\n"
       "  # The papers' Kinect v1; the reduced FOV is derived from the tolerances.\n"
       "  name: kinect-v1\n"
       "  hfov_deg: 57\n"
       "  vfov_deg: 43\n"
       "  depth_min: 0.45\n"
       "  depth_max: 4.5\n"
       "  resolution: [640, 480]\n"
       "  tolerances: {angle_deg: 2, roll_deg: 1, translation_m: 0.03}\n"
       "\n"
       "bounds:\n"
       "  pitch_deg: [10, 30]        # positive looks down\n"
       "  yaw_offset_deg: [-70, 70]  # from the wall's inward normal\n"
       "\n"
       "roi:\n"
       "  # The floor 0.3 m from every wall and 0.2 m from every obstacle, at the\n"
       "  # heights below, sampled every `step` on a grid centred in its cells.\n"
       "  step: 0.1\n"
       "  origin: cell_centred\n"
       "  from_room: {clearance_m: 0.3, obstacle_clearance_m: 0.2, z: ["
    << Num(z_lo) << ", " << Num(z_hi)
    << "]}\n"
       "\n"
       "requirements:\n"
       "  k: 1            # cameras that must see every ROI point\n"
       "  occlusion: true # walls and obstacles block the view\n";
  return s.str();
}

int RunInit(const InitOptions& o) {
  if (!(o.ceiling_m > 0.0) || !std::isfinite(o.ceiling_m))
    throw InputError("", 0, "--ceiling", "must be > 0 m (got " + Num(o.ceiling_m) + ")");
  const std::string text = StarterScene(o, ParseFloor(o.floor));
  // The scene loader checks the polygon (simple, non-zero area) and the rail.
  try {
    const std::filesystem::path dir = std::filesystem::path(o.output).parent_path();
    (void)geometry::ParseScene(text, o.output, dir.empty() ? "." : dir.string());
  } catch (const InputError& e) {
    throw InputError(
        "", 0, "--floor",
        "the floor does not make a valid scene: " + e.field() + ": " + e.problem());
  }
  std::error_code ec;
  if (!o.force && std::filesystem::exists(o.output, ec))
    throw InputError(o.output, 0, "",
                     "the file exists: not overwritten (use --force to replace it)");
  layout::WriteFileAtomically(o.output, text);
  std::cout << "wrote " << o.output << "\n";
  return kExitOk;
}

}  // namespace

Verb AddSceneVerb(CLI::App& app) {
  auto options = std::make_shared<InitOptions>();
  CLI::App* cmd =
      app.add_subcommand("scene", "Scene files: `scene init` writes a starter");
  cmd->require_subcommand(1);
  CLI::App* init = cmd->add_subcommand(
      "init", "Write a commented starter scene for a floor plan and a ceiling height");
  init->add_option("--floor", options->floor,
                   "floor polygon vertices \"x,y x,y ...\" in metres")
      ->required();
  init->add_option("--ceiling", options->ceiling_m, "ceiling height above the floor, m")
      ->required();
  init->add_option("-o,--output", options->output, "scene file to write")
      ->capture_default_str();
  init->add_flag("--force", options->force, "replace an existing file");
  return {cmd, [options] { return RunInit(*options); }};
}

}  // namespace vantage::cli

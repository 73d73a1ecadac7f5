// `vantage validate SCENE`: loads and checks a scene alone and prints what it
// contains.

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "vantage/coverage/roi.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/geometry/units.hpp"
#include "verbs.hpp"

namespace vantage::cli {
namespace {

using geometry::RadToDeg;

std::string Format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

std::string Plural(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string DescribeFov(const geometry::FovLimits& f) {
  const double half_h = RadToDeg(std::atan(f.tan_half_h));
  const double half_v = RadToDeg(std::atan(f.tan_half_v));
  std::string out = Format("%.2f x %.2f deg (half %.2f / %.2f), depth %.3f - %.3f m",
                           2 * half_h, 2 * half_v, half_h, half_v, f.x_min, f.x_max);
  if (f.margin_y > 0.0 || f.margin_z > 0.0)
    out += Format(", margins y %.3f m, z %.3f m", f.margin_y, f.margin_z);
  return out;
}

std::string DescribeHeights(const geometry::Rail& rail) {
  double lo = rail.vertices().front().z(), hi = lo;
  for (const auto& v : rail.vertices()) {
    lo = std::min(lo, v.z());
    hi = std::max(hi, v.z());
  }
  return hi - lo < 1e-9 ? Format("height %.3f m", lo)
                        : Format("heights %.3f - %.3f m", lo, hi);
}

// One room mesh: its triangles (before and after decimation) and bounds, m.
void PrintMesh(const geometry::Room& room, size_t i) {
  const geometry::TriangleMesh& mesh = room.meshes[i];
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector3f& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  std::cout << "  mesh " << mesh.name << ": ";
  if (i < room.mesh_files.size() &&
      room.mesh_files[i].file_triangles != mesh.num_triangles())
    std::cout << room.mesh_files[i].file_triangles << " triangles decimated to "
              << mesh.num_triangles()
              << Format(" (deviation %.3g mm)", 1000.0 * room.mesh_files[i].deviation_m);
  else
    std::cout << Plural(mesh.num_triangles(), "triangle", "triangles");
  std::cout << Format(", bounds [%.3f, %.3f, %.3f] - [%.3f, %.3f, %.3f] m\n", lo.x(),
                      lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
}

void PrintSummary(const geometry::Scene& scene, const coverage::RoiSamples& roi) {
  std::cout << "scene         " << scene.source_path
            << (scene.name.empty() ? "" : " (" + scene.name + ")") << "\n";
  const geometry::Room& room = scene.room;
  if (room.empty()) {
    std::cout << "room          empty\n";
  } else {
    std::cout << "room          " << Plural(room.boxes.size(), "box", "boxes") << ", "
              << Plural(room.prisms.size(), "prism", "prisms") << ", "
              << Plural(room.meshes.size(), "mesh", "meshes") << " ("
              << room.Triangulate().num_triangles() << " triangles)\n";
    for (size_t i = 0; i < room.meshes.size(); ++i) PrintMesh(room, i);
    if (room.shell)
      std::cout << "  shell       "
                << Plural(room.shell->floors.size(), "floor polygon", "floor polygons")
                << ", " << Plural(room.shell->holes.size(), "hole", "holes")
                << Format(", ceiling %.3f m", room.shell->ceiling_m) << "\n";
  }
  std::cout << "rails         " << scene.rails.size() << "\n";
  for (const auto& rail : scene.rails) {
    std::cout << "  " << rail.id() << ": length " << Format("%.3f m", rail.length())
              << ", "
              << Plural(rail.vertices().size() - (rail.closed() ? 1 : 0), "vertex",
                        "vertices")
              << ", " << (rail.closed() ? "closed" : "open") << ", inward "
              << (rail.inward() == geometry::InwardSide::kLeft ? "left" : "right") << ", "
              << DescribeHeights(rail) << "\n";
  }
  // Rails and surfaces with bounds of their own (not the global ones).
  auto angles = [](const geometry::StateBounds& b) {
    return Format("pitch %.1f to %.1f deg, ", RadToDeg(b.pitch_min),
                  RadToDeg(b.pitch_max)) +
           Format("yaw offset %.1f to %.1f deg", RadToDeg(b.yaw_offset_min),
                  RadToDeg(b.yaw_offset_max));
  };
  const std::string global = angles(scene.bounds);
  for (size_t r = 0; r < scene.rails.size(); ++r)
    if (angles(scene.RailBounds(r)) != global)
      std::cout << "  " << scene.rails[r].id()
                << " bounds: " << angles(scene.RailBounds(r)) << "\n";
  if (!scene.surfaces.empty()) {
    std::cout << "surfaces      " << scene.surfaces.size() << "\n";
    for (size_t f = 0; f < scene.surfaces.size(); ++f) {
      const geometry::Surface& s = scene.surfaces[f];
      std::cout << "  " << s.id() << ": "
                << (s.kind() == geometry::SurfaceKind::kCeiling ? "ceiling" : "patch")
                << ", " << Plural(s.polygon_uv().size(), "corner", "corners") << ", "
                << geometry::SurfaceGrid(s, s.spacing_m()).size() << " positions at "
                << Format("%.3f m", s.spacing_m()) << "; "
                << angles(scene.SurfaceBounds(f)) << "\n";
    }
  }
  const geometry::CameraModel& cam = scene.camera;
  std::cout << "camera        " << cam.name << ", " << cam.width_px << " x "
            << cam.height_px << " px\n";
  std::cout << "  full FOV    " << DescribeFov(cam.FullFov()) << "\n";
  std::cout << "  reduced FOV " << DescribeFov(cam.ReducedFov())
            << (cam.explicit_reduced ? " (given in the scene)"
                                     : " (derived from the tolerances)")
            << "\n";
  if (cam.explicit_reduced)
    std::cout << "  derived FOV "
              << DescribeFov(geometry::DeriveReducedFov(cam, cam.tolerances))
              << " (from the tolerances, not used)\n";
  const geometry::Tolerances& t = cam.tolerances;
  std::cout << "  tolerances  "
            << Format("angle %.2f deg, roll %.2f deg, translation %.3f m",
                      RadToDeg(t.angle_rad), RadToDeg(t.roll_rad), t.translation_m)
            << "\n";
  const geometry::StateBounds& b = scene.bounds;
  std::cout << "bounds        "
            << Format(
                   "pitch %.1f to %.1f deg, yaw offset %.1f to %.1f deg; readjust +-%.2f "
                   "m, +-%.1f deg, +-%.1f deg",
                   RadToDeg(b.pitch_min), RadToDeg(b.pitch_max),
                   RadToDeg(b.yaw_offset_min), RadToDeg(b.yaw_offset_max), b.readjust_s_m,
                   RadToDeg(b.readjust_pitch), RadToDeg(b.readjust_yaw))
            << "\n";
  std::cout << "roi           " << roi.size() << " points";
  if (roi.is_grid()) std::cout << Format(", grid step %.3f m", roi.step_m);
  std::cout << " (" << Plural(scene.roi.boxes.size(), "box", "boxes") << ", "
            << Plural(scene.roi.polygons.size(), "polygon", "polygons") << ", "
            << Plural(scene.roi.exclusions.size(), "exclusion", "exclusions")
            << (scene.roi.octomap_file ? ", octomap " + *scene.roi.octomap_file : "")
            << (scene.roi.from_room ? ", from_room" : "")
            << (scene.roi.points_file ? ", points file " + *scene.roi.points_file : "")
            << ")\n";
  const geometry::Requirements& r = scene.requirements;
  std::cout << "requirements  k = " << r.k << ", occlusion "
            << (r.occlusion ? (room.empty() ? "on (room empty: nothing occludes)" : "on")
                            : "off")
            << ", face coverage ";
  if (r.face.enabled)
    std::cout << Format(
        "on (|alpha| <= %.1f deg, directions every %.1f deg, height %.2f m)",
        RadToDeg(r.face.max_angle_rad), RadToDeg(r.face.direction_step_rad),
        r.face.height_m);
  else
    std::cout << "off";
  std::cout << "\nOK\n";
}

}  // namespace

Verb AddValidateVerb(CLI::App& app) {
  auto scene_path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Check a scene file and print a summary (exit 0 when valid, 2 when not)");
  cmd->add_option("SCENE", *scene_path, "scene file (YAML)")->required();
  return {cmd, [scene_path] {
            const geometry::Scene scene = geometry::LoadScene(*scene_path);
            const coverage::RoiSamples roi = coverage::SampleRoi(scene);
            PrintSummary(scene, roi);
            return kExitOk;
          }};
}

}  // namespace vantage::cli

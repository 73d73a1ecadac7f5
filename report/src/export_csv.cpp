// Mounting quantities of a planned camera and the CSV table built from them.

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "vantage/geometry/format.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/report/export.hpp"

namespace vantage::report {
namespace {

using geometry::RadToDeg;

std::string Fixed(double v, int decimals) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;  // no "-0.000"
  return geometry::Fixed(v, decimals);
}

// RFC 4180: quote when the field holds a comma, quote or line break.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

Eigen::AlignedBox2d PlanExtent(const geometry::Scene& scene) {
  Eigen::AlignedBox2d box;
  for (const auto& rail : scene.rails)
    for (const auto& v : rail.vertices()) box.extend(Eigen::Vector2d(v.head<2>()));
  for (const auto& surface : scene.surfaces)
    for (const auto& v : surface.CornersWorld()) box.extend(Eigen::Vector2d(v.head<2>()));
  for (const auto& b : scene.room.boxes) {
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    for (int sx : {-1, 1})
      for (int sy : {-1, 1}) {
        const Eigen::Vector2d local(sx * b.half_extents.x(), sy * b.half_extents.y());
        box.extend(Eigen::Vector2d(b.center.x() + c * local.x() - s * local.y(),
                                   b.center.y() + s * local.x() + c * local.y()));
      }
  }
  for (const auto& p : scene.room.prisms)
    for (const auto& v : p.xy) box.extend(v);
  if (scene.room.shell)
    for (const auto& f : scene.room.shell->floors)
      for (const auto& v : f) box.extend(v);
  for (const auto& m : scene.room.meshes)
    for (const auto& v : m.vertices) box.extend(Eigen::Vector2d(v.x(), v.y()));
  for (const auto& b : scene.roi.boxes) {
    box.extend(Eigen::Vector2d(b.min.head<2>()));
    box.extend(Eigen::Vector2d(b.max.head<2>()));
  }
  for (const auto& p : scene.roi.polygons)
    for (const auto& v : p.xy) box.extend(v);
  return box;
}

std::optional<ExportFormat> ParseExportFormat(std::string_view name) {
  std::string lower(name);
  for (char& c : lower)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "csv") return ExportFormat::kCsv;
  if (lower == "svg") return ExportFormat::kSvg;
  if (lower == "pdf") return ExportFormat::kPdf;
  if (lower == "json") return ExportFormat::kJson;
  if (lower == "html" || lower == "htm") return ExportFormat::kHtml;
  return std::nullopt;
}

const char* ToString(ExportFormat format) {
  switch (format) {
    case ExportFormat::kCsv:
      return "csv";
    case ExportFormat::kSvg:
      return "svg";
    case ExportFormat::kPdf:
      return "pdf";
    case ExportFormat::kJson:
      return "json";
    case ExportFormat::kHtml:
      return "html";
  }
  return "?";
}

MountingInstructions ComputeMounting(const geometry::Scene& scene,
                                     const layout::PlacedCamera& camera) {
  MountingInstructions m;
  m.camera_id = camera.id;
  m.position_world = camera.position;
  m.height_m = camera.position.z();
  m.yaw_world_rad = camera.orientation.yaw;
  m.pitch_rad = camera.orientation.pitch;
  m.roll_rad = camera.orientation.roll;
  m.tolerances = scene.camera.tolerances;
  m.wall_normal_yaw_rad = camera.orientation.yaw;

  if (camera.rail) {
    const geometry::Rail* rail = scene.FindRail(camera.rail->rail_id);
    if (rail != nullptr) {
      m.rail_id = rail->id();
      const double length = rail->length();
      m.s_m = camera.rail->state.s;
      if (rail->closed()) {
        m.s_m = std::fmod(m.s_m, length);
        if (m.s_m < 0.0) m.s_m += length;
      } else {
        m.s_m = std::clamp(m.s_m, 0.0, length);
      }
      const std::vector<double>& cum = rail->cumulative_lengths();
      // Closed rails repeat the first vertex last: leave the repeat out.
      const int vertices = static_cast<int>(cum.size()) - (rail->closed() ? 1 : 0);
      double best = std::numeric_limits<double>::infinity();
      for (int v = 0; v < vertices; ++v) {
        double delta = m.s_m - cum[v];  // > 0: the camera lies towards the end
        if (rail->closed()) {
          // The shorter way round a closed rail.
          if (delta > 0.5 * length) delta -= length;
          if (delta < -0.5 * length) delta += length;
        }
        if (std::abs(delta) < best - 1e-12) {
          best = std::abs(delta);
          m.nearest_vertex = v;
          m.from_nearest_vertex_m = std::abs(delta);
          m.towards_end = delta >= 0.0;
        }
      }
      m.nearest_vertex_world = rail->vertices()[m.nearest_vertex];
      m.wall_normal_yaw_rad = rail->BaseYawAt(m.s_m);
      m.yaw_from_normal_rad =
          geometry::WrapAngle(camera.orientation.yaw - m.wall_normal_yaw_rad);
    }
  } else if (camera.surface) {
    if (const geometry::Surface* surface =
            scene.FindSurface(camera.surface->surface_id)) {
      m.surface_id = surface->id();
      m.surface_u_m = camera.surface->state.u;
      m.surface_v_m = camera.surface->state.v;
      m.wall_normal_yaw_rad = surface->base_yaw();
      m.yaw_from_normal_rad =
          geometry::WrapAngle(camera.orientation.yaw - m.wall_normal_yaw_rad);
    }
  }

  const Eigen::Vector3d axis =
      geometry::RotationFromYpr(camera.orientation) * Eigen::Vector3d::UnitX();
  double t_floor = std::numeric_limits<double>::infinity();
  if (axis.z() < -1e-9 && camera.position.z() > 0.0) {
    t_floor = -camera.position.z() / axis.z();
    const Eigen::Vector3d target = camera.position + t_floor * axis;
    m.floor_target_world = Eigen::Vector3d(target.x(), target.y(), 0.0);
    m.floor_target_distance_m = (target.head<2>() - camera.position.head<2>()).norm();
  }
  // Exit of the axis from the plan extent (slab test on x and y).
  const Eigen::AlignedBox2d box = PlanExtent(scene);
  if (!box.isEmpty() && box.contains(Eigen::Vector2d(camera.position.head<2>()))) {
    double t_exit = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 2; ++a) {
      if (std::abs(axis[a]) < 1e-12) continue;
      const double bound = axis[a] > 0 ? box.max()[a] : box.min()[a];
      t_exit = std::min(t_exit, (bound - camera.position[a]) / axis[a]);
    }
    if (t_exit > 1e-6 && std::isfinite(t_exit) && t_exit < t_floor)
      m.wall_target_world = camera.position + t_exit * axis;
  }
  return m;
}

std::string ExportCsv(const geometry::Scene& scene, const layout::Layout& layout) {
  std::string out =
      "id,rail_id,s_m,nearest_vertex,vertex_x_m,vertex_y_m,from_vertex_m,height_m,"
      "x_m,y_m,z_m,yaw_world_deg,yaw_from_normal_deg,wall_normal_yaw_deg,pitch_deg,"
      "roll_deg,floor_target_x_m,floor_target_y_m,floor_target_distance_m,"
      "wall_target_x_m,wall_target_y_m,wall_target_z_m,"
      "tol_yaw_pitch_deg,tol_roll_deg,tol_position_m,surface_id,surface_u_m,"
      "surface_v_m\n";
  for (const layout::PlacedCamera& cam : layout.cameras) {
    const MountingInstructions m = ComputeMounting(scene, cam);
    const bool on_rail = !m.rail_id.empty();
    const bool on_surface = !m.surface_id.empty();
    std::string row = CsvField(m.camera_id) + "," + CsvField(m.rail_id) + ",";
    if (on_rail) {
      row +=
          Fixed(m.s_m, 4) + ",V" + std::to_string(m.nearest_vertex) + "," +
          Fixed(m.nearest_vertex_world.x(), 4) + "," +
          Fixed(m.nearest_vertex_world.y(), 4) + "," +
          Fixed(m.towards_end ? m.from_nearest_vertex_m : -m.from_nearest_vertex_m, 4) +
          ",";
    } else {
      row += ",,,,,";
    }
    row += Fixed(m.height_m, 4) + "," + Fixed(m.position_world.x(), 4) + "," +
           Fixed(m.position_world.y(), 4) + "," + Fixed(m.position_world.z(), 4) + "," +
           Fixed(RadToDeg(m.yaw_world_rad), 3) + ",";
    row += on_rail || on_surface ? Fixed(RadToDeg(m.yaw_from_normal_rad), 3) + "," +
                                       Fixed(RadToDeg(m.wall_normal_yaw_rad), 3) + ","
                                 : std::string(",,");
    row += Fixed(RadToDeg(m.pitch_rad), 3) + "," + Fixed(RadToDeg(m.roll_rad), 3) + ",";
    if (m.floor_target_world) {
      row += Fixed(m.floor_target_world->x(), 4) + "," +
             Fixed(m.floor_target_world->y(), 4) + "," +
             Fixed(m.floor_target_distance_m, 4) + ",";
    } else {
      row += ",,,";
    }
    if (m.wall_target_world) {
      row += Fixed(m.wall_target_world->x(), 4) + "," +
             Fixed(m.wall_target_world->y(), 4) + "," +
             Fixed(m.wall_target_world->z(), 4) + ",";
    } else {
      row += ",,,";
    }
    row += Fixed(RadToDeg(m.tolerances.angle_rad), 3) + "," +
           Fixed(RadToDeg(m.tolerances.angle_rad + m.tolerances.roll_rad), 3) + "," +
           Fixed(m.tolerances.translation_m, 4) + ",";
    row += on_surface ? CsvField(m.surface_id) + "," + Fixed(m.surface_u_m, 4) + "," +
                            Fixed(m.surface_v_m, 4) + "\n"
                      : std::string(",,\n");
    out += row;
  }
  return out;
}

}  // namespace vantage::report

#include "vantage/planning/relaxed_bound.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "run_helpers.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/geometry/units.hpp"

// Why the relaxed sets are supersets (the soundness argument of the bound).
//
// Notation: the centre pose of a cell has rotation R_c and position O_c; any pose
// of the cell has R, O. For a world point P let w = P - O and q = R^T w (what
// the pose sees), and p = R_c^T (P - O_c) (what we test); |q| = |w| and
// |p - R_c^T w| = |O - O_c| <= r_t.
//
// Plane widening. A FOV plane through the camera with unit normal n (camera
// frame) has world normal N = R n for the pose and N_c = R_c n for the centre.
// For any vector w the angle between w and N differs from that between w and
// N_c by at most angle(N, N_c) =: omega (triangle inequality on the sphere), so
// the signed angle of w above the plane changes by at most omega. With R =
// Rz(psi) Ry(theta) (roll 0), by the triangle inequality through
// Rz(psi) Ry(theta_c) n:
//   angle(N, N_c) <= angle(u, Rz(psi - psi_c) u) + angle(n, Ry(theta - theta_c) n),
// u = Ry(theta_c) n, and a unit vector at angle alpha from an axis, turned by phi
// about it, moves by 2 asin(sin alpha sin(phi / 2)) (RailCellWidening). A
// general rotation by an angle r moves every vector by <= r (Uniform). The
// cells bound |psi - psi_c| <= yaw_bound (half the yaw-offset width plus the
// largest change of the rail's base yaw over the s interval) and
// |theta - theta_c| <= pitch_bound (half the pitch width). Translation radius
// r_t: the 3-D path length along the rail from s_c to the farther end of the
// interval (>= the straight distance).
//
// The FOV F = {q : x_min <= q_x <= x_max, |q_y| <= th q_x - m_y,
// |q_z| <= tv q_x - m_z}. For q in F: |q_y| <= th q_x, |q_z| <= tv q_x, hence
//   |q| <= rho_max = x_max sqrt(1 + th^2 + tv^2),  tan(gamma) <= T = sqrt(th^2 + tv^2)
// with gamma the angle between q and the optical axis.
//
// (a) Side planes, e.g. q_y <= th q_x - m_y, i.e. n.q >= m' with the unit
// normal n = (th, -1, 0) / sqrt(1 + th^2) and m' = m_y / sqrt(1 + th^2) >= 0.
// In world terms N.w >= m'. Let beta = asin(N.w / |w|) in [asin(m'/|w|), pi/2],
// the angle of w above the pose's plane. Above the centre's plane the angle is
// beta_c >= beta - omega >= -omega > -pi/2 (omega < pi/2), and as sin is
// increasing on [-pi/2, pi/2]:
//   N_c.w = |w| sin(beta_c) >= |w| sin(asin(m'/|w|) - omega)
//         = m' cos omega - sqrt(|w|^2 - m'^2) sin omega >= m' cos omega - |w| sin omega,
// with |w| = |q| <= min(|p| + r_t, rho_max). Since n.p = N_c.(P - O_c) >=
// N_c.w - r_t:
//   n.p >= m' cos omega - min(|p| + r_t, rho_max) sin omega - r_t.
// The other three side planes likewise, each with its own omega.
// (b) Near plane (omega = the axis widening): the angle between w and the
// centre's axis is <= gamma + omega, so p_x + r_t >= (R_c e_x).w
//   >= |q| cos(gamma + omega) = q_x cos omega - |q_perp| sin omega >= q_x c1,
// c1 = cos omega - T sin omega; >= x_min c1 when c1 >= 0, else >= x_max c1.
// Also |p| >= |q| - r_t >= x_min - r_t.
// (c) Far plane: (R_c e_x).w <= |q| cos(max(0, gamma - omega)), which is <= |q|
// <= q_x / cos(gamma) <= x_max / cos omega when gamma <= omega, else
// = q_x cos omega + |q_perp| sin omega <= x_max (cos omega + T sin omega). So
//   p_x <= x_max max(1 / cos omega, cos omega + T sin omega) + r_t,
//   |p| <= rho_max + r_t.
// The planar (2-D) version is the same with z dropped: T = th,
// rho_max = x_max sqrt(1 + th^2), rotations about z. If a widening reaches
// pi/2 the test keeps only what stays valid (the |p| range).
//
// Every inequality gets a slack that exceeds the float rounding of the
// evaluation (RelaxedVisible) and the gap between the engine's float test and
// FovLimits::Contains (the engine's inward tolerance is larger than both), so a
// point the engine reports visible from any pose of the cell is in the set.
// relaxed_bound_test checks all of this on random poses inside cells.

namespace vantage::planning {

using detail::SecondsSince;

namespace {

using Clock = std::chrono::steady_clock;
using coverage::Bitset;

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

// Equal intervals <= step over [lo, hi] (one when the range is empty).
std::vector<std::pair<double, double>> Intervals(double lo, double hi, double step,
                                                 bool single) {
  const double span = hi - lo;
  if (single || span <= 1e-12) return {{lo, hi}};
  const int n = std::max(1, static_cast<int>(std::ceil(span / step - 1e-9)));
  std::vector<std::pair<double, double>> out;
  for (int i = 0; i < n; ++i)
    out.emplace_back(lo + span * i / n, i + 1 == n ? hi : lo + span * (i + 1) / n);
  return out;
}

// 3-D path length along the rail between s1 <= s2 (both in [0, length]); edges
// of zero horizontal length (vertical steps) add their height change.
double PathLength3d(const geometry::Rail& rail, double s1, double s2) {
  const auto& cum = rail.cumulative_lengths();
  const auto& v = rail.vertices();
  double total = 0.0;
  for (int e = 0; e < rail.num_edges(); ++e) {
    const double a = cum[e], b = cum[e + 1];
    const double len_xy = b - a;
    const double len_3d = (v[e + 1] - v[e]).norm();
    if (len_xy <= 1e-12) {
      if (a >= s1 && a <= s2) total += len_3d;
      continue;
    }
    const double lo = std::max(a, s1), hi = std::min(b, s2);
    if (hi > lo) total += (hi - lo) * (len_3d / len_xy);
  }
  return total;
}

double AngleDiff(double a, double b) { return std::abs(geometry::WrapAngle(a - b)); }

struct SInterval {
  double lo, hi, mid;
  double base_in;      // BaseYawAt(mid)
  double base_var;     // sup |base(s) - base_in| over the interval's own points
  double translation;  // m
};

std::vector<SInterval> SIntervals(const geometry::Rail& rail, double s_step) {
  const double length = rail.length();
  const double cz = rail.corner_zone_m();
  const auto& cum = rail.cumulative_lengths();
  std::vector<double> cuts{0.0, length};
  auto add_vertex = [&](double v) {
    for (double c : {v - cz, v, v + cz})
      if (c > 0.0 && c < length) cuts.push_back(c);
  };
  for (size_t e = 1; e + 1 < cum.size(); ++e) add_vertex(cum[e]);
  if (rail.closed()) {
    if (cz < length) cuts.push_back(cz);
    if (length - cz > 0.0) cuts.push_back(length - cz);
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<double> unique;
  for (double c : cuts)
    if (unique.empty() || c - unique.back() > 1e-7) unique.push_back(c);
  if (unique.back() < length) unique.back() = length;  // the end is a cut

  std::vector<SInterval> out;
  for (size_t i = 0; i + 1 < unique.size(); ++i) {
    const double a = unique[i], b = unique[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / s_step - 1e-9)));
    for (int j = 0; j < n; ++j) {
      SInterval iv;
      iv.lo = a + (b - a) * j / n;
      iv.hi = j + 1 == n ? b : a + (b - a) * (j + 1) / n;
      iv.mid = 0.5 * (iv.lo + iv.hi);
      out.push_back(iv);
    }
  }
  // Base yaw inside each interval: constant by construction of the cuts; sampled
  // anyway (interior points and just inside both ends) so that a rail whose base
  // yaw varied otherwise would still get a sound (larger) bound.
  for (SInterval& iv : out) {
    iv.base_in = rail.BaseYawAt(iv.mid);
    iv.base_var = 0.0;
    const double w = iv.hi - iv.lo;
    std::vector<double> probes;
    for (int t = 1; t < 16; ++t) probes.push_back(iv.lo + w * t / 16.0);
    for (double d : {1e-9, 1e-7, 2e-7})
      if (d < 0.5 * w) {
        probes.push_back(iv.lo + d);
        probes.push_back(iv.hi - d);
      }
    for (double s : probes)
      iv.base_var = std::max(iv.base_var, AngleDiff(rail.BaseYawAt(s), iv.base_in));
    iv.translation =
        std::max(PathLength3d(rail, iv.lo, iv.mid), PathLength3d(rail, iv.mid, iv.hi));
  }
  // Each cut point's own base yaw belongs to a neighbour that has the same
  // value; if none has it, the interval on its right (or the last one) counts
  // the jump in its bound.
  const size_t n = out.size();
  for (size_t i = 0; i <= n; ++i) {
    const double s = i < n ? out[i].lo : out[n - 1].hi;
    if (rail.closed() && i == n) continue;  // s = length is s = 0
    const double y = rail.BaseYawAt(s);
    const bool right_ok = i < n && AngleDiff(y, out[i].base_in) <= 1e-12;
    size_t left = i > 0 ? i - 1 : (rail.closed() ? n - 1 : n);
    const bool left_ok = left < n && AngleDiff(y, out[left].base_in) <= 1e-12;
    if (right_ok || left_ok) continue;
    const size_t owner = i < n ? i : n - 1;
    out[owner].base_var = std::max(out[owner].base_var, AngleDiff(y, out[owner].base_in));
  }
  return out;
}

}  // namespace

std::string StateCellOptions::validate() const {
  if (!Positive(s_step_m)) return "cell s step must be a positive number of metres";
  if (!Positive(pitch_step_rad)) return "cell pitch step must be a positive angle";
  if (!Positive(yaw_step_rad)) return "cell yaw step must be a positive angle";
  return {};
}

std::vector<StateCell> MakeStateCells(const geometry::Scene& scene,
                                      const StateCellOptions& options) {
  if (std::string e = options.validate(); !e.empty())
    throw std::invalid_argument("state cells: " + e);
  if (scene.rails.empty())
    throw std::invalid_argument("state cells: the scene has no rails");
  std::vector<StateCell> cells;
  for (size_t r = 0; r < scene.rails.size(); ++r) {
    // Each rail's own bounds: the cells cover exactly its feasible states.
    const auto& b = scene.RailBounds(r);
    const auto pitch =
        Intervals(b.pitch_min, b.pitch_max, options.pitch_step_rad, options.single_pitch);
    const auto yaw =
        Intervals(b.yaw_offset_min, b.yaw_offset_max, options.yaw_step_rad, false);
    for (const SInterval& iv : SIntervals(scene.rails[r], options.s_step_m)) {
      for (const auto& [p_lo, p_hi] : pitch) {
        for (const auto& [y_lo, y_hi] : yaw) {
          StateCell c;
          c.rail = static_cast<int>(r);
          c.s_lo = iv.lo;
          c.s_hi = iv.hi;
          c.pitch_lo = p_lo;
          c.pitch_hi = p_hi;
          c.yaw_lo = y_lo;
          c.yaw_hi = y_hi;
          c.centre = {iv.mid, 0.5 * (p_lo + p_hi), 0.5 * (y_lo + y_hi)};
          // Half widths measured from the computed centre (rounding-safe).
          const double dp = std::max(c.centre.pitch - p_lo, p_hi - c.centre.pitch);
          const double dy =
              std::max(c.centre.yaw_offset - y_lo, y_hi - c.centre.yaw_offset);
          c.yaw_bound_rad = iv.base_var + dy + 1e-12;
          c.pitch_bound_rad = dp + 1e-12;
          c.rotation_bound_rad = c.yaw_bound_rad + c.pitch_bound_rad;
          c.translation_bound_m = iv.translation + 1e-12;
          cells.push_back(c);
        }
      }
    }
  }
  return cells;
}

StateCell MakeStateCell(const geometry::Scene& scene, int rail, double s_lo, double s_hi,
                        double pitch_lo, double pitch_hi, double yaw_lo, double yaw_hi,
                        double base_yaw_var_rad) {
  const geometry::Rail& r = scene.rails.at(static_cast<size_t>(rail));
  StateCell c;
  c.rail = rail;
  c.s_lo = s_lo;
  c.s_hi = s_hi;
  c.pitch_lo = pitch_lo;
  c.pitch_hi = pitch_hi;
  c.yaw_lo = yaw_lo;
  c.yaw_hi = yaw_hi;
  c.centre = {0.5 * (s_lo + s_hi), 0.5 * (pitch_lo + pitch_hi), 0.5 * (yaw_lo + yaw_hi)};
  // Base yaw: the given bound (which accounts for the ends: a cut point's
  // own value may belong to a neighbour, see SIntervals), raised by probes as
  // in SIntervals (interior points and just inside both ends).
  const double base_in = r.BaseYawAt(c.centre.s);
  double base_var = base_yaw_var_rad;
  const double w = s_hi - s_lo;
  std::vector<double> probes;
  for (int t = 1; t < 16; ++t) probes.push_back(s_lo + w * t / 16.0);
  for (double d : {1e-9, 1e-7, 2e-7})
    if (d < 0.5 * w) {
      probes.push_back(s_lo + d);
      probes.push_back(s_hi - d);
    }
  for (double s : probes)
    base_var = std::max(base_var, AngleDiff(r.BaseYawAt(s), base_in));
  const double dp = std::max(c.centre.pitch - pitch_lo, pitch_hi - c.centre.pitch);
  const double dy = std::max(c.centre.yaw_offset - yaw_lo, yaw_hi - c.centre.yaw_offset);
  c.yaw_bound_rad = base_var + dy + 1e-12;
  c.pitch_bound_rad = dp + 1e-12;
  c.rotation_bound_rad = c.yaw_bound_rad + c.pitch_bound_rad;
  c.translation_bound_m =
      std::max(PathLength3d(r, s_lo, c.centre.s), PathLength3d(r, c.centre.s, s_hi)) +
      1e-12;
  return c;
}

double BaseYawVariation(const StateCell& c) {
  const double dy =
      std::max(c.centre.yaw_offset - c.yaw_lo, c.yaw_hi - c.centre.yaw_offset);
  return std::max(0.0, c.yaw_bound_rad - dy) + 1e-12;
}

PlaneWidening PlaneWidening::Uniform(double r_a) { return {r_a, r_a, r_a, r_a, r_a}; }

PlaneWidening RailCellWidening(const geometry::FovLimits& fov, double centre_pitch,
                               double yaw_bound, double pitch_bound) {
  const Eigen::Matrix3d ry = geometry::RotationFromYpr({0.0, centre_pitch, 0.0});
  const double sy = std::sin(0.5 * std::min(yaw_bound, geometry::kPi));
  const double sp = std::sin(0.5 * std::min(pitch_bound, geometry::kPi));
  auto turn = [&](Eigen::Vector3d n) {
    n.normalize();
    const Eigen::Vector3d u = ry * n;
    const double yaw_part = 2.0 * std::asin(std::min(1.0, u.head<2>().norm() * sy));
    const double pitch_part =
        2.0 * std::asin(std::min(1.0, std::hypot(n.x(), n.z()) * sp));
    return yaw_part + pitch_part + 1e-12;
  };
  const double th = fov.tan_half_h, tv = fov.tan_half_v;
  PlaneWidening w;
  w.left = turn({th, -1.0, 0.0});
  w.right = turn({th, 1.0, 0.0});
  w.top = turn({tv, 0.0, -1.0});
  w.bottom = turn({tv, 0.0, 1.0});
  w.axis = turn({1.0, 0.0, 0.0});
  return w;
}

RelaxedFov::RelaxedFov(const geometry::FovLimits& fov, const PlaneWidening& w, double r_t,
                       bool planar, double slack) {
  Coeffs& c = c_;
  c.planar = planar;
  c.r_t = r_t;
  const double th = fov.tan_half_h, tv = fov.tan_half_v;
  const double t2 = planar ? th * th : th * th + tv * tv;
  c.rho_max = fov.x_max * std::sqrt(1.0 + t2);
  c.norm_lo = fov.x_min - r_t - slack;
  c.norm_hi = c.rho_max + r_t + slack;
  const double limit = 0.5 * geometry::kPi - 1e-9;
  const double widest =
      std::max({w.axis, w.left, w.right, planar ? 0.0 : w.top, planar ? 0.0 : w.bottom});
  if (!(widest < limit)) {
    c.norm_only = true;
    return;
  }
  const double nh = 1.0 / std::sqrt(1.0 + th * th), nv = 1.0 / std::sqrt(1.0 + tv * tv);
  auto plane = [&](double nx, double ny, double nz, double margin, double omega) {
    Plane p;
    p.nx = nx;
    p.ny = ny;
    p.nz = nz;
    p.threshold = margin * std::cos(omega) - r_t - slack;
    p.sin_w = std::sin(omega);
    return p;
  };
  c.planes[0] = plane(th * nh, -nh, 0.0, fov.margin_y * nh, w.left);
  c.planes[1] = plane(th * nh, nh, 0.0, fov.margin_y * nh, w.right);
  c.planes[2] = plane(tv * nv, 0.0, -nv, fov.margin_z * nv, w.top);
  c.planes[3] = plane(tv * nv, 0.0, nv, fov.margin_z * nv, w.bottom);
  const double T = std::sqrt(t2);
  const double ca = std::cos(w.axis), sa = std::sin(w.axis);
  const double c1 = ca - T * sa;
  c.x_lo = (c1 >= 0.0 ? fov.x_min * c1 : fov.x_max * c1) - r_t - slack;
  c.x_hi = fov.x_max * std::max(1.0 / ca, ca + T * sa) + r_t + slack;
}

bool RelaxedFov::Contains(const Eigen::Vector3d& p) const {
  const Coeffs& c = c_;
  const double norm = c.planar ? p.head<2>().norm() : p.norm();
  if (!(norm >= c.norm_lo && norm <= c.norm_hi)) return false;
  if (c.norm_only) return true;
  if (!(p.x() >= c.x_lo && p.x() <= c.x_hi)) return false;
  const double reach = std::min(norm + c.r_t, c.rho_max);
  const int planes = c.planar ? 2 : 4;
  for (int i = 0; i < planes; ++i) {
    const Plane& q = c.planes[i];
    const double z = c.planar ? 0.0 : p.z();
    if (!(q.nx * p.x() + q.ny * p.y() + q.nz * z >= q.threshold - q.sin_w * reach))
      return false;
  }
  return true;
}

namespace {

// Slack for a float evaluation over coordinates up to `scale` metres: far above
// the float rounding of p (~10 operations of relative error 6e-8) and of the
// float coefficients.
double FloatSlack(double scale) { return 2e-5 + 4e-6 * scale; }

double RoiScale(const coverage::RoiSamples& roi, const Eigen::Vector3d& o) {
  double m = o.cwiseAbs().maxCoeff();
  for (size_t i = 0; i < roi.size(); ++i)
    m = std::max({m, std::abs(static_cast<double>(roi.x[i])),
                  std::abs(static_cast<double>(roi.y[i])),
                  std::abs(static_cast<double>(roi.z[i]))});
  return m;
}

// Float constants of one relaxed test (RelaxedFov::Coeffs, camera R^T and O).
struct KernelConsts {
  float m[3][3];
  float ox, oy, oz;
  float norm_lo, norm_hi, x_lo, x_hi, r_t, rho;
  float pn[4][3], pt[4], ps[4];
  int norm_only;
};

// Branch-free and without sqrt so that the 64-point inner loop vectorises; a
// clone per ISA is picked at load time. With a = |p| + r_t, the side test
// n.p >= t - s min(a, rho) is (n.p >= t - s rho) and (E >= -s |p|) with
// E = n.p - t + s r_t, i.e. E >= 0 or s^2 |p|^2 >= E^2 (s >= 0); the |p| range
// is tested on squares (norm_lo^2 only when norm_lo > 0). The slack of
// FloatSlack covers the rounding of either form.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void RelaxedKernel(const KernelConsts& k, const float* xs, const float* ys, const float* zs,
                   size_t num_words, uint64_t* words) {
  const float lo2 = k.norm_lo > 0.0f ? k.norm_lo * k.norm_lo : 0.0f;
  const float hi2 = k.norm_hi * k.norm_hi;
  float far_t[4], s2[4], srt[4];
  for (int i = 0; i < 4; ++i) {
    far_t[i] = k.pt[i] - k.ps[i] * k.rho;
    s2[i] = k.ps[i] * k.ps[i];
    srt[i] = k.ps[i] * k.r_t - k.pt[i];
  }
  for (size_t w = 0; w < num_words; ++w) {
    unsigned char in[64];
    const float* x = xs + 64 * w;
    const float* y = ys + 64 * w;
    const float* z = zs + 64 * w;
    for (int b = 0; b < 64; ++b) {
      const float dx = x[b] - k.ox, dy = y[b] - k.oy, dz = z[b] - k.oz;
      const float px = k.m[0][0] * dx + k.m[0][1] * dy + k.m[0][2] * dz;
      const float py = k.m[1][0] * dx + k.m[1][1] * dy + k.m[1][2] * dz;
      const float pz = k.m[2][0] * dx + k.m[2][1] * dy + k.m[2][2] * dz;
      const float n2 = px * px + py * py + pz * pz;
      int ok = (n2 >= lo2) & (n2 <= hi2);
      int sides = (px >= k.x_lo) & (px <= k.x_hi);
      for (int i = 0; i < 4; ++i) {
        const float np = k.pn[i][0] * px + k.pn[i][1] * py + k.pn[i][2] * pz;
        const float e = np + srt[i];
        sides &= (np >= far_t[i]) & ((e >= 0.0f) | (s2[i] * n2 >= e * e));
      }
      ok &= sides | k.norm_only;
      in[b] = static_cast<unsigned char>(ok);
    }
    uint64_t bits = 0;
    for (int b = 0; b < 64; ++b) bits |= static_cast<uint64_t>(in[b]) << b;
    words[w] = bits;
  }
}

void RelaxedMaskWords(const RelaxedFov::Coeffs& c, const geometry::Pose& centre,
                      const coverage::RoiSamples& roi, uint64_t* words,
                      size_t num_words) {
  KernelConsts k;
  const Eigen::Matrix3d rt = centre.linear().transpose();
  const Eigen::Vector3d o = centre.translation();
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q) k.m[r][q] = static_cast<float>(rt(r, q));
  k.ox = static_cast<float>(o.x());
  k.oy = static_cast<float>(o.y());
  k.oz = static_cast<float>(o.z());
  k.norm_lo = static_cast<float>(c.norm_lo);
  k.norm_hi = static_cast<float>(c.norm_hi);
  k.x_lo = static_cast<float>(c.x_lo);
  k.x_hi = static_cast<float>(c.x_hi);
  k.r_t = static_cast<float>(c.r_t);
  k.rho = static_cast<float>(c.rho_max);
  for (int i = 0; i < 4; ++i) {
    k.pn[i][0] = static_cast<float>(c.planes[i].nx);
    k.pn[i][1] = static_cast<float>(c.planes[i].ny);
    k.pn[i][2] = static_cast<float>(c.planes[i].nz);
    k.pt[i] = static_cast<float>(c.planes[i].threshold);
    k.ps[i] = static_cast<float>(c.planes[i].sin_w);
  }
  k.norm_only = c.norm_only ? 1 : 0;
  RelaxedKernel(k, roi.x.data(), roi.y.data(), roi.z.data(), num_words, words);
}

}  // namespace

Bitset RelaxedVisible(const coverage::RoiSamples& roi, const geometry::FovLimits& fov,
                      const geometry::Pose& centre, const PlaneWidening& w, double r_t) {
  Bitset out(roi.size());
  const RelaxedFov relaxed(fov, w, r_t, false,
                           FloatSlack(RoiScale(roi, centre.translation())));
  RelaxedMaskWords(relaxed.coeffs(), centre, roi, out.data(), out.num_words());
  out.ClearPadding();
  return out;
}

Bitset RelaxedFaceVisible(const coverage::FaceElements& el,
                          const geometry::FovLimits& fov, double max_angle_rad,
                          const geometry::Pose& centre, const PlaneWidening& w,
                          double r_yaw, double r_t, coverage::FaceFovTest test) {
  Bitset out(el.size());
  const size_t nd = el.psi.size();
  if (nd == 0) return out;
  const bool planar = test == coverage::FaceFovTest::kHorizontal;
  // FaceVisible works in double; a small slack covers its rounding.
  const RelaxedFov relaxed(fov, planar ? PlaneWidening::Uniform(r_yaw) : w, r_t, planar,
                           1e-7);
  const Eigen::Vector3d o = centre.translation();
  const Eigen::Matrix3d rt = centre.linear().transpose();
  const Eigen::Vector3d forward = centre.linear().col(0);
  const double psi_c = std::atan2(forward.y(), forward.x());
  const double cos_c = std::cos(psi_c), sin_c = std::sin(psi_c);
  // Uniform directions psi_k = k * step allow an index-range fill.
  const double step = nd > 1 ? el.psi[1] - el.psi[0] : 2.0 * geometry::kPi;
  bool uniform = nd > 1;
  for (size_t d = 0; d < nd && uniform; ++d)
    uniform = std::abs(el.psi[d] - static_cast<double>(d) * step) <= 1e-12;
  for (size_t col = 0; col < el.xy.size(); ++col) {
    const Eigen::Vector3d p(el.xy[col].x(), el.xy[col].y(), el.height_m);
    Eigen::Vector3d pc;
    if (planar) {
      const double dx = p.x() - o.x(), dy = p.y() - o.y();
      pc = Eigen::Vector3d(cos_c * dx + sin_c * dy, -sin_c * dx + cos_c * dy, 0.0);
    } else {
      pc = rt * (p - o);
    }
    if (!relaxed.Contains(pc)) continue;
    const double ddx = o.x() - p.x(), ddy = o.y() - p.y();
    const double dist = std::hypot(ddx, ddy);
    const size_t base = col * nd;
    if (dist <= r_t) {
      for (size_t d = 0; d < nd; ++d) out.Set(base + d);
      continue;
    }
    const double bearing = std::atan2(ddy, ddx);
    const double limit =
        max_angle_rad + coverage::kFaceAngleTolerance + std::asin(r_t / dist) + 1e-9;
    if (limit >= geometry::kPi) {
      for (size_t d = 0; d < nd; ++d) out.Set(base + d);
      continue;
    }
    if (!uniform) {
      for (size_t d = 0; d < nd; ++d)
        if (AngleDiff(el.psi[d], bearing) <= limit) out.Set(base + d);
      continue;
    }
    // Indices k with |wrap(k step - bearing)| <= limit: k in [ceil((b - l) /
    // step), floor((b + l) / step)] modulo nd; one index of margin each side is
    // checked exactly.
    const long lo = static_cast<long>(std::floor((bearing - limit) / step)) - 1;
    const long hi = static_cast<long>(std::ceil((bearing + limit) / step)) + 1;
    for (long k = lo; k <= hi && k - lo < static_cast<long>(nd); ++k) {
      const size_t d = static_cast<size_t>(((k % static_cast<long>(nd)) + nd) % nd);
      if (AngleDiff(el.psi[d], bearing) <= limit) out.Set(base + d);
    }
  }
  return out;
}

std::string ContinuousBoundOptions::validate() const {
  if (std::string e = cells.validate(); !e.empty()) return e;
  if (std::string e = cover.validate(); !e.empty()) return e;
  if (threads < 0) return "threads must be >= 0";
  return {};
}

ContinuousBound ComputeContinuousBound(const geometry::Scene& scene,
                                       const geometry::FovLimits& fov,
                                       const BoundElements& elements,
                                       const std::vector<int>& demand,
                                       const ContinuousBoundOptions& options,
                                       const StopToken* stop,
                                       const ProgressSink& progress) {
  if (std::string e = options.validate(); !e.empty())
    throw std::invalid_argument("continuous bound: " + e);
  if ((elements.roi == nullptr) == (elements.faces == nullptr))
    throw std::invalid_argument(
        "continuous bound: give either ROI points or face elements");
  const auto t0 = Clock::now();
  ContinuousBound result;
  const size_t num_elements =
      elements.roi ? elements.roi->size() : elements.faces->size();
  if (demand.size() != num_elements)
    throw std::invalid_argument(
        "continuous bound: demand size does not match the elements");

  const std::vector<StateCell> cells = MakeStateCells(scene, options.cells);
  result.cells = cells.size();
  std::vector<geometry::Pose> centres;
  centres.reserve(cells.size());
  std::vector<PlaneWidening> widening;
  widening.reserve(cells.size());
  for (const StateCell& c : cells) {
    centres.push_back(scene.rails[c.rail].WorldTCamera(c.centre));
    widening.push_back(
        RailCellWidening(fov, c.centre.pitch, c.yaw_bound_rad, c.pitch_bound_rad));
    const PlaneWidening& w = widening.back();
    result.max_rotation_rad =
        std::max({result.max_rotation_rad, w.left, w.right, w.top, w.bottom, w.axis});
    result.max_translation_m = std::max(result.max_translation_m, c.translation_bound_m);
  }

  SetCoverProblem relaxed;
  relaxed.num_elements = num_elements;
  relaxed.columns.resize(cells.size());
  relaxed.demand = demand;
  int max_demand = 1;
  for (int d : demand) max_demand = std::max(max_demand, d);
  relaxed.k = max_demand;
  relaxed.max_uses = max_demand;  // several cameras may share one cell

  tbb::task_arena arena(options.threads > 0 ? options.threads
                                            : tbb::task_arena::automatic);
  constexpr size_t kChunk = 1024;
  for (size_t begin = 0; begin < cells.size(); begin += kChunk) {
    if (stop && stop->stop_requested()) return result;
    const size_t end = std::min(cells.size(), begin + kChunk);
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<size_t>(begin, end),
          [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i < r.end(); ++i) {
              const StateCell& c = cells[i];
              relaxed.columns[i] =
                  elements.roi ? RelaxedVisible(*elements.roi, fov, centres[i],
                                                widening[i], c.translation_bound_m)
                               : RelaxedFaceVisible(
                                     *elements.faces, fov, elements.face_max_angle_rad,
                                     centres[i], widening[i], c.yaw_bound_rad,
                                     c.translation_bound_m, elements.face_test);
            }
          });
    });
    if (progress) {
      Progress p;
      p.phase = "bound-sets";
      p.fraction = static_cast<double>(end) / static_cast<double>(cells.size());
      p.elapsed_s = SecondsSince(t0);
      progress(p);
    }
  }

  SetCoverOptions cover_options = options.cover;
  if (options.known_upper_bound > 0)
    cover_options.stop_at_lower_bound = options.known_upper_bound;
  const SetCoverResult cover =
      SolveSetCover(relaxed, cover_options, stop, [&](const Progress& e) {
        if (!progress) return;
        Progress p = e;
        p.phase = "bound";
        p.elapsed_s = SecondsSince(t0);
        progress(p);
      });
  result.seconds = SecondsSince(t0);
  // A required element that no relaxed set contains would mean the relaxation
  // is not a superset of some grid candidate's set: refuse the bound.
  if (cover.uncoverable > 0 || cover.short_of_k > 0) return result;
  result.bound = std::max(cover.lower_bound, cover.trivial_lower_bound);
  result.trivial_bound = cover.trivial_lower_bound;
  result.relaxed_cover = cover.count;
  result.ilp_optimal = cover.status == SetCoverResult::Status::kOptimal;
  // A stopped or time-limited solve still gives a valid (weaker) bound: CBC's
  // bound is proven whenever it is reported.
  result.valid = true;
  return result;
}

}  // namespace vantage::planning

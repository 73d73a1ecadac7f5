#include "vantage/coverage/volume.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_scenes.hpp"
#include "vantage/coverage/fov.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"

namespace vantage::coverage {
namespace {

using testing::FurnishedLab;
using testing::MakeBox;
using testing::PaperReducedFov;
using testing::RandomPose;
using testing::SeedLab;

// Points of the closed cube of half side h around c: a (n+1)^3 lattice (corners,
// edges, faces, inside) and `extra` uniform random points.
std::vector<Eigen::Vector3d> FineSamples(const Eigen::Vector3d& c, double h, int n,
                                         int extra, std::mt19937& rng) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k)
        out.push_back(
            c + h * (Eigen::Vector3d(i, j, k) * (2.0 / n) - Eigen::Vector3d::Ones()));
  std::uniform_real_distribution<double> u(-h, h);
  for (int e = 0; e < extra; ++e)
    out.push_back(c + Eigen::Vector3d(u(rng), u(rng), u(rng)));
  return out;
}

bool InsideRemoved(const CellOccluders& occ, const Eigen::Vector3d& p) {
  for (const auto& r : occ.removed)
    if (r.contains(p)) return true;
  return false;
}

TEST(ErodeFov, BallOfTheRadiusStaysInside) {
  const geometry::FovLimits fov = PaperReducedFov();
  const double r = 0.12;
  const geometry::FovLimits eroded = ErodeFov(fov, r);
  ASSERT_EQ(eroded.validate(), "");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.0, 5.0), uy(-2.5, 2.5), uz(-2.0, 2.0),
      un(-1.0, 1.0);
  int inside = 0, tight = 0;
  for (int t = 0; t < 4000; ++t) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    if (!eroded.Contains(p.x(), p.y(), p.z())) continue;
    ++inside;
    // Every point of the sphere of radius r around p is in the original FOV.
    for (int d = 0; d < 200; ++d) {
      Eigen::Vector3d v(un(rng), un(rng), un(rng));
      if (v.norm() < 1e-6) continue;
      const Eigen::Vector3d q = p + r * v.normalized();
      ASSERT_TRUE(fov.Contains(q.x(), q.y(), q.z()))
          << "p " << p.transpose() << " q " << q.transpose();
    }
    // Tightness: a slightly larger ball leaves the FOV when p is near the eroded
    // boundary (the erosion is exact, not merely conservative).
    const double gap =
        std::min({p.x() - eroded.x_min, eroded.x_max - p.x(),
                  (eroded.tan_half_h * p.x() - eroded.margin_y - std::abs(p.y())) /
                      std::sqrt(1 + eroded.tan_half_h * eroded.tan_half_h),
                  (eroded.tan_half_v * p.x() - eroded.margin_z - std::abs(p.z())) /
                      std::sqrt(1 + eroded.tan_half_v * eroded.tan_half_v)});
    if (gap < 0.01) {
      bool left = false;
      for (int d = 0; d < 4000 && !left; ++d) {
        Eigen::Vector3d v(un(rng), un(rng), un(rng));
        if (v.norm() < 1e-6) continue;
        const Eigen::Vector3d q = p + (r + 0.02) * v.normalized();
        left = !fov.Contains(q.x(), q.y(), q.z());
      }
      EXPECT_TRUE(left);
      ++tight;
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(tight, 5);
}

TEST(CellBallRadius, HoldsTheCube) {
  EXPECT_NEAR(CellBallRadius(0.1), std::sqrt(3.0) * 0.05 + kCellSlack, 1e-15);
  EXPECT_GT(CellBallRadius(0.2), Eigen::Vector3d::Constant(0.1).norm());
}

// A scene of random boxes (some rotated, some axis-aligned), a convex and a
// non-convex prism and loose triangles, with coordinates that are exact floats
// (so the float triangles are the solids).
geometry::Room RandomRoom(std::mt19937& rng) {
  auto q = [&](double lo, double hi) {
    std::uniform_int_distribution<int> u(static_cast<int>(lo * 16),
                                         static_cast<int>(hi * 16));
    return u(rng) / 16.0;
  };
  geometry::Room room;
  for (int b = 0; b < 4; ++b) {
    const double yaw = b % 2 == 0 ? 0.0 : q(0.0, 1.5);
    room.boxes.push_back(MakeBox({q(0.5, 2.5), q(0.5, 3.0), q(0.3, 1.5)},
                                 {q(0.0625, 0.5), q(0.0625, 0.5), q(0.0625, 0.8)}, yaw));
  }
  geometry::ExtrudedPolygon convex;
  convex.xy = {{2.0, 2.5}, {2.5, 2.5}, {2.25, 3.0}};
  convex.z_min = 0.5;
  convex.z_max = 1.25;
  room.prisms.push_back(convex);
  geometry::ExtrudedPolygon ell;
  ell.xy = {{0.25, 0.25}, {1.0, 0.25}, {1.0, 0.5}, {0.5, 0.5}, {0.5, 1.0}, {0.25, 1.0}};
  ell.z_min = 0.0;
  ell.z_max = q(0.5, 1.5);
  room.prisms.push_back(ell);
  geometry::TriangleMesh loose;
  loose.name = "loose";
  for (int t = 0; t < 3; ++t) {
    const Eigen::Vector3f a(q(0.0, 3.0), q(0.0, 3.5), q(0.5, 2.0));
    loose.vertices.push_back(a);
    loose.vertices.push_back(a +
                             Eigen::Vector3f(q(-0.5, 0.5), q(-0.5, 0.5), q(-0.5, 0.5)));
    loose.vertices.push_back(a +
                             Eigen::Vector3f(q(-0.5, 0.5), q(-0.5, 0.5), q(-0.5, 0.5)));
    loose.triangles.push_back(Eigen::Vector3i(3 * t, 3 * t + 1, 3 * t + 2));
  }
  room.meshes.push_back(loose);
  return room;
}

// The rule's claim, brute force: every fine sample of a cell the rule clears,
// outside the room's solids and the removed boxes, has a free segment.
TEST(CellMayBeOccluded, NeverClearsAnOccludedPoint) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-0.5, 3.5), uy(-0.5, 4.0), uz(0.1, 2.8),
      uh(0.03, 0.15);
  int cleared = 0, flagged = 0, flagged_but_free = 0;
  for (int scene = 0; scene < 12; ++scene) {
    geometry::Room room = RandomRoom(rng);
    std::vector<geometry::Box> exclusions = {MakeBox({1.5, 1.5, 0.5}, {0.3, 0.3, 0.25})};
    const CellOccluders occ = MakeCellOccluders(room, exclusions);
    ASSERT_EQ(occ.num_triangles(), room.Triangulate().num_triangles());
    const NaiveRayCaster naive(room.Triangulate());
    for (int t = 0; t < 150; ++t) {
      const Eigen::Vector3d o =
          Eigen::Vector3f(ux(rng), uy(rng), uz(rng)).cast<double>();  // a float origin
      const Eigen::Vector3d c(ux(rng), uy(rng), uz(rng));
      const double h = uh(rng);
      const bool may = CellMayBeOccluded(occ, o, c, h);
      bool any_occluded = false;
      for (const Eigen::Vector3d& p : FineSamples(c, h, 6, 200, rng)) {
        if (room.InsideSolid(p) || InsideRemoved(occ, p)) continue;
        const bool blocked = naive.SegmentOccluded(o, p);
        any_occluded = any_occluded || blocked;
        if (!may) {
          ASSERT_FALSE(blocked) << "cell " << c.transpose() << " h " << h << " origin "
                                << o.transpose() << " sample " << p.transpose();
        }
      }
      (may ? flagged : cleared)++;
      if (may && !any_occluded) ++flagged_but_free;
    }
  }
  // Both outcomes occur, and the rule is not merely "everything is occluded".
  EXPECT_GT(cleared, 300);
  EXPECT_GT(flagged, 300);
  EXPECT_LT(flagged_but_free, flagged / 2);
}

// A cell touching a solid's face (grid points next to a wall or a table top)
// is cleared: the face is not in the way of the cell's points.
TEST(CellMayBeOccluded, CellsAgainstSolidsAndExclusions) {
  geometry::Room room;
  room.boxes.push_back(MakeBox({1.0, 1.0, 0.375}, {0.5, 0.5, 0.375}));       // top 0.75
  room.boxes.push_back(MakeBox({3.0, 1.0, 0.375}, {0.5, 0.5, 0.375}, 0.5));  // rotated
  geometry::TriangleMesh top;  // a table top as a loose quad at z = 0.75
  top.vertices = {
      {4.5f, 0.5f, 0.75f}, {5.5f, 0.5f, 0.75f}, {5.5f, 1.5f, 0.75f}, {4.5f, 1.5f, 0.75f}};
  top.triangles = {{0, 1, 2}, {0, 2, 3}};
  room.meshes.push_back(top);
  const std::vector<geometry::Box> under = {
      MakeBox({5.0, 1.0, 0.375}, {0.5, 0.5, 0.375})};
  const CellOccluders occ = MakeCellOccluders(room, under);
  const Eigen::Vector3d above(1.0, 1.0, 2.6), above_mesh(5.0, 1.0, 2.6);
  // Straddling the box's top (centre above it) and the mesh top (the part below
  // is in the exclusion): cleared from above.
  EXPECT_FALSE(CellMayBeOccluded(occ, above, {1.0, 1.0, 0.8}, 0.1));
  EXPECT_FALSE(CellMayBeOccluded(occ, above_mesh, {5.0, 1.0, 0.8}, 0.1));
  // Without the exclusion the mesh top cuts the cell: not cleared.
  EXPECT_TRUE(
      CellMayBeOccluded(MakeCellOccluders(room), above_mesh, {5.0, 1.0, 0.8}, 0.1));
  // Straddling the rotated box's side, seen from that side.
  const Eigen::Vector3d c_side(3.0 + 0.5 * std::cos(0.5), 1.0 + 0.5 * std::sin(0.5), 0.6);
  const Eigen::Vector3d o_side =
      c_side + 2.0 * Eigen::Vector3d(std::cos(0.5), std::sin(0.5), 0.4);
  EXPECT_FALSE(CellMayBeOccluded(occ, o_side, c_side, 0.1));
  // Behind the box from the camera: occluded.
  EXPECT_TRUE(CellMayBeOccluded(occ, {-1.0, 1.0, 0.5}, {2.0, 1.0, 0.4}, 0.05));
}

// The culled per-call path equals the per-cell reference.
TEST(CellRayCaster, EqualsTheReference) {
  std::mt19937 rng(5);
  const geometry::Room room = RandomRoom(rng);
  auto occ = std::make_shared<CellOccluders>(MakeCellOccluders(room));
  const double half = 0.05;
  const CellRayCaster caster(occ, half);
  EXPECT_EQ(caster.num_triangles(), room.Triangulate().num_triangles());
  std::uniform_real_distribution<double> ux(0.0, 3.0), uy(0.0, 3.5), uz(0.2, 2.5);
  std::vector<float> tx, ty, tz;
  for (int i = 0; i < 3000; ++i) {
    tx.push_back(static_cast<float>(ux(rng)));
    ty.push_back(static_cast<float>(uy(rng)));
    tz.push_back(static_cast<float>(uz(rng)));
  }
  int hits = 0;
  for (int c = 0; c < 5; ++c) {
    const Eigen::Vector3f o(ux(rng), uy(rng), 2.5f);
    std::vector<uint8_t> out(tx.size(), 7);
    caster.Occluded(o, tx.data(), ty.data(), tz.data(), tx.size(), out.data());
    for (size_t i = 0; i < tx.size(); ++i) {
      const bool ref = CellMayBeOccluded(*occ, o.cast<double>(),
                                         Eigen::Vector3d(tx[i], ty[i], tz[i]), half);
      ASSERT_EQ(out[i], ref ? 1 : 0) << i;
      hits += out[i];
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_LT(hits, 5 * 3000 - 100);
}

// Counts of CheckCertificate.
struct CertificateCheck {
  size_t certified = 0, uncertain = 0, samples = 0;
};

// The certificate, brute force: for each pose, every cell MakeVolumeEngine
// certifies is covered at every fine sample (outside solids and exclusions) by
// that camera: inside its reduced FOV by the boundary tolerance (double and the
// engine's float rule) and unoccluded (the naive ray caster).
CertificateCheck CheckCertificate(const geometry::Scene& scene,
                                  const std::vector<geometry::Pose>& poses,
                                  std::mt19937& rng) {
  const CoverageEngine cells = MakeVolumeEngine(scene);
  const CoverageEngine samples = MakeEngine(scene);
  EXPECT_TRUE(cells.has_occlusion());
  const geometry::FovLimits fov = scene.camera.ReducedFov();
  const CellOccluders occ = MakeCellOccluders(scene.room, scene.roi.exclusions);
  const NaiveRayCaster naive(scene.room.Triangulate());
  const RoiSamples& roi = cells.roi();
  const double h = 0.5 * roi.step_m;
  CertificateCheck out;
  for (const geometry::Pose& pose : poses) {
    const Bitset cert = cells.Visible(pose);
    const Bitset seen = samples.Visible(pose);
    Bitset unsure = seen;
    unsure.AndNot(cert);
    out.uncertain += unsure.Count();
    const Eigen::Vector3d o = pose.translation().cast<float>().cast<double>();
    const FovCoeffs k = MakeFovCoeffs(fov, pose);
    for (size_t i : cert.Indices()) {
      EXPECT_TRUE(seen.Test(i));  // a certified cell's centre is covered
      ++out.certified;
      for (const Eigen::Vector3d& p : FineSamples(roi.point(i), h, 4, 20, rng)) {
        if (scene.room.InsideSolid(p) || InsideRemoved(occ, p)) continue;
        ++out.samples;
        const Eigen::Vector3f pf = p.cast<float>();
        const bool ok = FovInsideExact(fov, pose.inverse() * p) &&
                        FovInsideFloat(k, pf.x(), pf.y(), pf.z()) &&
                        !naive.SegmentOccluded(o, p);
        if (!ok) {
          ADD_FAILURE() << "cell " << i << " sample " << p.transpose() << " camera "
                        << o.transpose();
          return out;
        }
      }
    }
  }
  return out;
}

// Random layouts in the furnished lab (boxes, one rotated) with an exclusion.
TEST(MakeVolumeEngine, CertifiedCellsAreCoveredEverywhere) {
  geometry::Scene scene = FurnishedLab();
  scene.roi.step_m = 0.2;
  scene.roi.exclusions.push_back(MakeBox({2.4, 2.6, 0.8}, {0.3, 0.3, 0.3}));
  std::mt19937 rng(21);
  std::vector<geometry::Pose> poses;
  for (int t = 0; t < 24; ++t) poses.push_back(RandomPose(rng));
  const CertificateCheck c = CheckCertificate(scene, poses, rng);
  EXPECT_GT(c.certified, 500u);
  EXPECT_GT(c.uncertain, 100u);
  EXPECT_GT(c.samples, 20000u);
}

// The bundled office: walls, a pillar, a rotated cabinet, an L-shaped shelf
// (non-convex prism), a table mesh over an exclusion; cameras near the ceiling.
TEST(MakeVolumeEngine, CertifiedCellsAreCoveredEverywhereInTheOffice) {
  const geometry::Scene scene = geometry::LoadScene(std::string(VANTAGE_SOURCE_DIR) +
                                                    "/examples/office/scene.yaml");
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> ux(0.1, 7.9), uy(0.1, 3.9), uwing(4.0, 6.9),
      uz(1.8, 2.7), uyaw(-geometry::kPi, geometry::kPi),
      upitch(geometry::DegToRad(10), geometry::DegToRad(50));
  std::vector<geometry::Pose> poses;
  for (int t = 0; t < 16; ++t) {
    Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    if (t % 3 == 0) p = {0.1 + 3.8 * (ux(rng) - 0.1) / 7.8, uwing(rng), uz(rng)};
    poses.push_back(geometry::MakeWorldTCamera(p, {uyaw(rng), upitch(rng), 0.0}));
  }
  const CertificateCheck c = CheckCertificate(scene, poses, rng);
  EXPECT_GT(c.certified, 500u);
  EXPECT_GT(c.uncertain, 50u);
  EXPECT_GT(c.samples, 20000u);
}

TEST(MakeVolumeEngine, RejectsNonGridAndOversizedCells) {
  const RoiSamples loose = MakeSamples({{1.0, 1.0, 1.0}});
  EXPECT_THROW(MakeCellEngine(loose, PaperReducedFov(), nullptr), vantage::InputError);
  geometry::Scene scene = SeedLab();
  scene.roi.step_m = 2.5;  // a ball of 2.2 m radius fits in no Kinect FOV
  try {
    MakeVolumeEngine(scene);
    FAIL() << "no error";
  } catch (const vantage::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("roi.step"), std::string::npos) << e.what();
  }
}

TEST(CountVolume, PartitionsTheCells) {
  // 6 cells, k = 1: camera A samples 0-3 and certifies 0-1, camera B samples
  // 2-4 and certifies 4.
  Bitset sa(6), sb(6), ca(6), cb(6);
  for (int i : {0, 1, 2, 3}) sa.Set(i);
  for (int i : {2, 3, 4}) sb.Set(i);
  for (int i : {0, 1}) ca.Set(i);
  cb.Set(4);
  Bitset uncertain;
  const VolumeCounts v = CountVolume({sa, sb}, {ca, cb}, 6, 1, &uncertain);
  EXPECT_EQ(v.cells, 6u);
  EXPECT_EQ(v.covered, 3u);
  EXPECT_EQ(v.uncertain, 2u);  // 2, 3
  EXPECT_EQ(v.uncovered, 1u);  // 5
  EXPECT_TRUE(uncertain.Test(2) && uncertain.Test(3) && !uncertain.Test(4));
  // k = 2: only cells 2 and 3 are sampled twice, none certified twice.
  const VolumeCounts v2 = CountVolume({sa, sb}, {ca, cb}, 6, 2);
  EXPECT_EQ(v2.covered, 0u);
  EXPECT_EQ(v2.uncertain, 2u);
  EXPECT_EQ(v2.uncovered, 4u);
}

// The room shell's walls are occluders of the volume test too: a cell behind
// the L's inner wall may be occluded, one in plain sight of a wall-mounted
// camera is not.
TEST(CellOccluders, IncludeTheRoomShell) {
  geometry::Room room;
  geometry::RoomShell shell;
  shell.floors = {{{0, 0}, {6, 0}, {6, 3}, {3, 3}, {3, 6}, {0, 6}}};
  shell.ceiling_m = 2.8;
  room.shell = shell;
  const CellOccluders occ = MakeCellOccluders(room);
  EXPECT_EQ(occ.num_triangles(), geometry::Triangulate(shell).num_triangles());
  const Eigen::Vector3d wall_camera(6.0, 1.5, 2.6);
  EXPECT_FALSE(CellMayBeOccluded(occ, wall_camera, {4.0, 1.5, 1.0}, 0.05));
  EXPECT_TRUE(CellMayBeOccluded(occ, wall_camera, {1.5, 5.5, 1.0}, 0.05));
}

}  // namespace
}  // namespace vantage::coverage

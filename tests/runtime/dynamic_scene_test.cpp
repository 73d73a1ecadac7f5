#include "vantage/runtime/dynamic_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

namespace vantage::runtime {
namespace {

using geometry::Pose;
using geometry::TriangleMesh;

// Every undirected edge of a closed surface belongs to exactly two triangles.
bool IsClosed(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      int a = t[e], b = t[(e + 1) % 3];
      if (a > b) std::swap(a, b);
      ++edges[{a, b}];
    }
  }
  for (const auto& [edge, count] : edges)
    if (count != 2) return false;
  return !edges.empty();
}

// Signed volume by the divergence theorem; |V| checks size and closure.
double Volume(const TriangleMesh& mesh) {
  double v = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return std::abs(v);
}

Pose At(const Eigen::Vector3d& p, double yaw = 0.0) {
  Pose pose = Pose::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = p;
  return pose;
}

Eigen::Vector3d MeshMin(const TriangleMesh& m) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9);
  for (const auto& v : m.vertices) lo = lo.cwiseMin(v.cast<double>());
  return lo;
}
Eigen::Vector3d MeshMax(const TriangleMesh& m) {
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& v : m.vertices) hi = hi.cwiseMax(v.cast<double>());
  return hi;
}
Eigen::Vector3d MeshMean(const TriangleMesh& m) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const auto& v : m.vertices) s += v.cast<double>();
  return s / static_cast<double>(m.vertices.size());
}

TEST(MakeBox, ClosedWithAnalyticVolumeAndCorners) {
  const Pose pose = At({1, 2, 3}, 0.4);
  const TriangleMesh box = MakeBox(pose, {0.1, 0.2, 0.3});
  EXPECT_EQ(box.num_triangles(), 12u);
  EXPECT_TRUE(IsClosed(box));
  EXPECT_NEAR(Volume(box), 0.2 * 0.4 * 0.6, 1e-6);
  for (const auto& v : box.vertices) {
    const Eigen::Vector3d local = pose.inverse() * v.cast<double>();
    EXPECT_NEAR(std::abs(local.x()), 0.1, 1e-6);
    EXPECT_NEAR(std::abs(local.y()), 0.2, 1e-6);
    EXPECT_NEAR(std::abs(local.z()), 0.3, 1e-6);
  }
}

TEST(MakeEllipsoid, VerticesOnSurfaceAndVolumeConverges) {
  const Pose pose = At({0.5, -1, 2}, 1.0);
  const Eigen::Vector3d r(0.1, 0.08, 0.12);
  const TriangleMesh e = MakeEllipsoid(pose, r, 48, 32);
  EXPECT_TRUE(IsClosed(e));
  for (const auto& v : e.vertices) {
    const Eigen::Vector3d l = pose.inverse() * v.cast<double>();
    EXPECT_NEAR(l.cwiseQuotient(r).norm(), 1.0, 1e-5);
  }
  const double exact = 4.0 / 3.0 * std::numbers::pi * r.prod();
  EXPECT_NEAR(Volume(e), exact, 0.02 * exact);  // inscribed polyhedron, slightly less
  EXPECT_LT(Volume(e), exact);
}

TEST(MakeCapsule, VerticesAtRadiusFromTheSegment) {
  const Eigen::Vector3d a(0, 0, 1), b(0.3, 0.4, 1.0);  // length 0.5
  const double r = 0.05;
  const TriangleMesh c = MakeCapsule(a, b, r, 32, 8);
  EXPECT_TRUE(IsClosed(c));
  for (const auto& v : c.vertices) {
    const Eigen::Vector3d p = v.cast<double>();
    const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    EXPECT_NEAR((p - (a + s * (b - a))).norm(), r, 1e-5);
  }
  const double exact =
      std::numbers::pi * r * r * 0.5 + 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(Volume(c), exact, 0.03 * exact);
}

TEST(MakeCylinder, EllipticSectionAndHeight) {
  const TriangleMesh c = MakeCylinder(At({1, 1, 1}), 0.2, 0.1, 0.5, 64);
  EXPECT_TRUE(IsClosed(c));
  EXPECT_NEAR(Volume(c), std::numbers::pi * 0.2 * 0.1 * 0.5, 0.01 * Volume(c));
  EXPECT_NEAR(MeshMax(c).z() - MeshMin(c).z(), 0.5, 1e-6);
  EXPECT_NEAR(MeshMax(c).x() - MeshMin(c).x(), 0.4, 1e-6);
  EXPECT_NEAR(MeshMax(c).y() - MeshMin(c).y(), 0.2, 1e-3);
}

TEST(AddPerson, BodyStandsOnTheFloorBelowTheHeadAndFacesYaw) {
  for (double yaw : {0.0, 1.0, -2.5}) {
    DynamicScene scene;
    PersonPose pose;
    pose.head_world = {1.0, 2.0, HeadCentreHeight(1.75)};
    pose.yaw = yaw;
    const PersonDimensions dims;
    AddPerson(pose, dims, 7, &scene);
    ASSERT_EQ(scene.persons.size(), 1u);
    EXPECT_EQ(scene.persons[0].object_id, 7);
    EXPECT_EQ(scene.persons[0].head_world, pose.head_world);
    EXPECT_EQ(scene.persons[0].yaw, yaw);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    const SceneBody* nose = nullptr;
    for (const auto& b : scene.bodies) {
      EXPECT_TRUE(IsPersonPart(b.part));
      EXPECT_EQ(b.object_id, 7);
      EXPECT_TRUE(IsClosed(b.mesh_world)) << b.name;
      lo = lo.cwiseMin(MeshMin(b.mesh_world));
      hi = hi.cwiseMax(MeshMax(b.mesh_world));
      if (b.name == "person7/nose") nose = &b;
    }
    EXPECT_NEAR(lo.z(), 0.0, 1e-5);   // feet on the floor
    EXPECT_NEAR(hi.z(), 1.75, 1e-5);  // top of the head
    // Within arm's reach of the head axis.
    EXPECT_LT((hi.head<2>() - pose.head_world.head<2>()).norm(), 0.6);
    ASSERT_NE(nose, nullptr);
    const Eigen::Vector2d forward(std::cos(yaw), std::sin(yaw));
    const Eigen::Vector2d to_nose =
        MeshMean(nose->mesh_world).head<2>() - pose.head_world.head<2>();
    EXPECT_GT(to_nose.dot(forward), dims.head_half_depth - 0.01);
    EXPECT_NEAR(std::abs(to_nose.dot(Eigen::Vector2d(-forward.y(), forward.x()))), 0.0,
                1e-5);
  }
}

TEST(AddPerson, RaisedArmReachesAboveTheHead) {
  DynamicScene scene;
  PersonPose pose;
  pose.right_arm_raise = std::numbers::pi;
  AddPerson(pose, {}, 0, &scene);
  double right_top = -1e9, left_top = -1e9;
  for (const auto& b : scene.bodies) {
    if (b.name == "person0/right_forearm") right_top = MeshMax(b.mesh_world).z();
    if (b.name == "person0/left_forearm") left_top = MeshMax(b.mesh_world).z();
  }
  EXPECT_GT(right_top, pose.head_world.z() + 0.3);
  EXPECT_LT(left_top, pose.head_world.z() - 0.4);  // still hanging
}

TEST(AddQuadrotor, SpanOfTheSheetAndTruthAtTheBodyOrigin) {
  DynamicScene scene;
  const QuadrotorShape shape;
  AddQuadrotor(At({1, 1, 2}, 0.3), shape, 3, &scene);
  ASSERT_EQ(scene.bodies.size(), 1u);
  EXPECT_EQ(scene.bodies[0].part, BodyPart::kQuadrotor);
  ASSERT_EQ(scene.quadrotors.size(), 1u);
  EXPECT_EQ(scene.quadrotors[0].position_world, Eigen::Vector3d(1, 1, 2));
  const TriangleMesh& m = scene.bodies[0].mesh_world;
  EXPECT_NEAR(MeshMax(m).x() - MeshMin(m).x(), 2 * shape.sheet_radius, 1e-3);
  EXPECT_NEAR(MeshMax(m).z(), 2.0 + 0.5 * shape.sheet_thickness, 1e-6);
  EXPECT_LT(MeshMin(m).z(), 2.0 - 0.01);  // PCB and motors below the sheet
}

TEST(AddEnclosure, InnerFacesAtTheGivenBounds) {
  geometry::Room room;
  AddEnclosure({0, 0}, {3, 3.5}, 0.0, 2.8, &room);
  ASSERT_EQ(room.boxes.size(), 6u);
  EXPECT_FALSE(room.InsideSolid({0.01, 0.01, 0.01}));
  EXPECT_FALSE(room.InsideSolid({2.99, 3.49, 2.79}));
  EXPECT_TRUE(room.InsideSolid({1.5, 1.5, -0.01}));
  EXPECT_TRUE(room.InsideSolid({1.5, 1.5, 2.81}));
  EXPECT_TRUE(room.InsideSolid({-0.01, 1.0, 1.0}));
  EXPECT_TRUE(room.InsideSolid({3.01, 1.0, 1.0}));
  EXPECT_TRUE(room.InsideSolid({1.0, -0.01, 1.0}));
  EXPECT_TRUE(room.InsideSolid({1.0, 3.51, 1.0}));
}

TEST(Validate, DimensionsAndShape) {
  EXPECT_EQ(PersonDimensions{}.validate(), "");
  PersonDimensions d;
  d.torso_depth = -0.1;
  EXPECT_NE(d.validate().find("torso_depth"), std::string::npos);
  EXPECT_EQ(QuadrotorShape{}.validate(), "");
  QuadrotorShape s;
  s.sheet_radius = 0.0;
  EXPECT_NE(s.validate(), "");
}

TEST(FunctionSceneSource, CallsTheFunctionWithTheTime) {
  FunctionSceneSource source([](double t) {
    DynamicScene s;
    s.time_s = t;
    return s;
  });
  EXPECT_EQ(source.At(1.25).time_s, 1.25);
}

}  // namespace
}  // namespace vantage::runtime

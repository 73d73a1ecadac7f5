#include "vantage/coverage/ray_caster.hpp"

#include <embree3/rtcore.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vantage::coverage {

// ---------------------------------------------------------------- Embree

struct EmbreeRayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  size_t triangles = 0;
  EmbreeOptions options;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

void ThrowOnEmbreeError(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree: ") + what + " failed (error " +
                             std::to_string(static_cast<int>(err)) + ")");
}

// The segment origin -> target as an Embree ray: direction = target - origin,
// so t runs 0..1 along the segment, trimmed by kSegmentEpsilon at both ends.
RTCRay SegmentRay(float ox, float oy, float oz, float x, float y, float z, unsigned id) {
  RTCRay r;
  r.org_x = ox;
  r.org_y = oy;
  r.org_z = oz;
  r.dir_x = x - ox;
  r.dir_y = y - oy;
  r.dir_z = z - oz;
  r.tnear = kSegmentEpsilon;
  r.tfar = 1.0f - kSegmentEpsilon;
  r.time = 0.0f;
  r.mask = ~0u;
  r.id = id;
  r.flags = 0;
  return r;
}

}  // namespace

EmbreeRayCaster::EmbreeRayCaster(const geometry::TriangleMesh& mesh,
                                 const EmbreeOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->triangles = mesh.num_triangles();
  impl_->options = options;
  if (mesh.triangles.empty()) return;  // nothing can occlude
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("Embree: rtcNewDevice failed");
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                              3 * sizeof(float), mesh.vertices.size()));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.triangles.size()));
  ThrowOnEmbreeError(impl_->device, "buffer allocation");
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int c = 0; c < 3; ++c) vertices[3 * i + c] = mesh.vertices[i][c];
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.triangles[i][c];
      if (v < 0 || static_cast<size_t>(v) >= mesh.vertices.size()) {
        rtcReleaseGeometry(geom);
        throw std::invalid_argument(
            "EmbreeRayCaster: triangle index out of range in mesh '" + mesh.name + "'");
      }
      indices[3 * i + c] = static_cast<unsigned>(v);
    }
  rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geom);
  impl_->scene = rtcNewScene(impl_->device);
  // Robust: watertight traversal, so a segment through a shared edge of two
  // triangles cannot slip between them.
  if (options.robust) rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  ThrowOnEmbreeError(impl_->device, "scene build");
}

EmbreeRayCaster::~EmbreeRayCaster() = default;

size_t EmbreeRayCaster::num_triangles() const { return impl_->triangles; }

void EmbreeRayCaster::Occluded(const Eigen::Vector3f& origin, const float* tx,
                               const float* ty, const float* tz, size_t n,
                               uint8_t* occluded) const {
  if (!impl_->scene) {
    std::fill(occluded, occluded + n, uint8_t{0});
    return;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // one origin, a cone of rays
  const float ox = origin.x(), oy = origin.y(), oz = origin.z();
  switch (impl_->options.query) {
    case EmbreeQuery::kPacket16: {
      alignas(64) RTCRay16 rays;
      alignas(64) int valid[16];
      for (size_t base = 0; base < n; base += 16) {
        const size_t m = std::min<size_t>(16, n - base);
        for (size_t l = 0; l < 16; ++l) {
          const size_t i = base + std::min(l, m - 1);  // inactive lanes repeat a ray
          rays.org_x[l] = ox;
          rays.org_y[l] = oy;
          rays.org_z[l] = oz;
          rays.dir_x[l] = tx[i] - ox;
          rays.dir_y[l] = ty[i] - oy;
          rays.dir_z[l] = tz[i] - oz;
          rays.tnear[l] = kSegmentEpsilon;
          rays.tfar[l] = 1.0f - kSegmentEpsilon;
          rays.time[l] = 0.0f;
          rays.mask[l] = ~0u;
          rays.id[l] = static_cast<unsigned>(l);
          rays.flags[l] = 0;
          valid[l] = l < m ? -1 : 0;
        }
        rtcOccluded16(valid, impl_->scene, &context, &rays);
        // Embree sets tfar = -inf for occluded rays.
        for (size_t l = 0; l < m; ++l) occluded[base + l] = rays.tfar[l] < 0.0f ? 1 : 0;
      }
      return;
    }
    case EmbreeQuery::kStream1M: {
      constexpr size_t kChunk = 256;
      RTCRay rays[kChunk];
      for (size_t base = 0; base < n; base += kChunk) {
        const size_t m = std::min(kChunk, n - base);
        for (size_t l = 0; l < m; ++l) {
          const size_t i = base + l;
          rays[l] = SegmentRay(ox, oy, oz, tx[i], ty[i], tz[i], static_cast<unsigned>(l));
        }
        rtcOccluded1M(impl_->scene, &context, rays, static_cast<unsigned>(m),
                      sizeof(RTCRay));
        for (size_t l = 0; l < m; ++l) occluded[base + l] = rays[l].tfar < 0.0f ? 1 : 0;
      }
      return;
    }
    case EmbreeQuery::kSingle: {
      for (size_t i = 0; i < n; ++i) {
        RTCRay r = SegmentRay(ox, oy, oz, tx[i], ty[i], tz[i], 0);
        rtcOccluded1(impl_->scene, &context, &r);
        occluded[i] = r.tfar < 0.0f ? 1 : 0;
      }
      return;
    }
  }
}

// ---------------------------------------------------------------- naive

NaiveRayCaster::NaiveRayCaster(geometry::TriangleMesh mesh) : mesh_(std::move(mesh)) {}

bool NaiveRayCaster::SegmentOccluded(const Eigen::Vector3d& o,
                                     const Eigen::Vector3d& target) const {
  const Eigen::Vector3d d = target - o;
  const double t_min = kSegmentEpsilon;
  const double t_max = 1.0 - static_cast<double>(kSegmentEpsilon);
  for (const auto& tri : mesh_.triangles) {
    const Eigen::Vector3d v0 = mesh_.vertices[tri[0]].cast<double>();
    const Eigen::Vector3d e1 = mesh_.vertices[tri[1]].cast<double>() - v0;
    const Eigen::Vector3d e2 = mesh_.vertices[tri[2]].cast<double>() - v0;
    const Eigen::Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300) continue;  // parallel or degenerate
    const double inv = 1.0 / det;
    const Eigen::Vector3d s = o - v0;
    const double u = s.dot(p) * inv;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) * inv;
    if (v < 0.0 || u + v > 1.0) continue;
    const double t = e2.dot(q) * inv;
    if (t >= t_min && t <= t_max) return true;
  }
  return false;
}

void NaiveRayCaster::Occluded(const Eigen::Vector3f& origin, const float* tx,
                              const float* ty, const float* tz, size_t n,
                              uint8_t* occluded) const {
  const Eigen::Vector3d o = origin.cast<double>();
  for (size_t i = 0; i < n; ++i)
    occluded[i] = SegmentOccluded(o, Eigen::Vector3d(tx[i], ty[i], tz[i])) ? 1 : 0;
}

}  // namespace vantage::coverage

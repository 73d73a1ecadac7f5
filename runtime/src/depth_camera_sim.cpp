#include "vantage/runtime/depth_camera_sim.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace vantage::runtime {
namespace {

void ThrowOnDeviceError(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) {
    std::ostringstream os;
    os << "Embree error " << static_cast<int>(err) << " in " << what;
    throw std::runtime_error(os.str());
  }
}

// Attaches `mesh` to `scene` with the given geometry id. Empty meshes are skipped.
void AttachMesh(RTCDevice device, RTCScene scene, const geometry::TriangleMesh& mesh,
                unsigned id) {
  if (mesh.triangles.empty()) return;
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                              3 * sizeof(float), mesh.vertices.size()));
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    v[3 * i] = mesh.vertices[i].x();
    v[3 * i + 1] = mesh.vertices[i].y();
    v[3 * i + 2] = mesh.vertices[i].z();
  }
  auto* t = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.triangles.size()));
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    t[3 * i] = static_cast<unsigned>(mesh.triangles[i].x());
    t[3 * i + 1] = static_cast<unsigned>(mesh.triangles[i].y());
    t[3 * i + 2] = static_cast<unsigned>(mesh.triangles[i].z());
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene, geom, id);
  rtcReleaseGeometry(geom);
}

// Owns an RTCScene.
struct SceneHandle {
  RTCScene scene = nullptr;
  SceneHandle() = default;
  explicit SceneHandle(RTCScene s) : scene(s) {}
  SceneHandle(const SceneHandle&) = delete;
  SceneHandle& operator=(const SceneHandle&) = delete;
  ~SceneHandle() {
    if (scene) rtcReleaseScene(scene);
  }
};

constexpr int kPacket = 16;

}  // namespace

struct DepthRenderer::Impl {
  RTCDevice device = nullptr;
  RTCScene static_scene = nullptr;  // nullptr when the room is empty
  size_t num_static = 0;
  ~Impl() {
    if (static_scene) rtcReleaseScene(static_scene);
    if (device) rtcReleaseDevice(device);
  }
};

DepthRenderer::DepthRenderer(const geometry::TriangleMesh& static_world)
    : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("Embree: rtcNewDevice failed");
  impl_->num_static = static_world.num_triangles();
  if (impl_->num_static > 0) {
    impl_->static_scene = rtcNewScene(impl_->device);
    rtcSetSceneFlags(impl_->static_scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(impl_->static_scene, RTC_BUILD_QUALITY_HIGH);
    AttachMesh(impl_->device, impl_->static_scene, static_world, 0);
    rtcCommitScene(impl_->static_scene);
    ThrowOnDeviceError(impl_->device, "static scene build");
  }
}

DepthRenderer::~DepthRenderer() = default;

size_t DepthRenderer::num_static_triangles() const { return impl_->num_static; }

RenderedView DepthRenderer::Render(const geometry::Pose& world_T_camera,
                                   const geometry::PinholeIntrinsics& k,
                                   const DynamicScene& bodies, bool with_labels,
                                   double max_range_m) const {
  const int w = k.width, h = k.height;
  RenderedView view;
  view.depth = DepthImage(w, h, 0.0f);
  view.cos_incidence.assign(static_cast<size_t>(w) * h, 0.0f);
  if (with_labels) view.labels.assign(static_cast<size_t>(w) * h, kLabelNone);

  // Small, per-call scene of the moving bodies: geometry id = body index.
  SceneHandle dynamic;
  if (!bodies.bodies.empty()) {
    dynamic.scene = rtcNewScene(impl_->device);
    rtcSetSceneFlags(dynamic.scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(dynamic.scene, RTC_BUILD_QUALITY_LOW);
    for (size_t i = 0; i < bodies.bodies.size(); ++i)
      AttachMesh(impl_->device, dynamic.scene, bodies.bodies[i].mesh_world,
                 static_cast<unsigned>(i));
    rtcCommitScene(dynamic.scene);
    ThrowOnDeviceError(impl_->device, "dynamic scene build");
  }
  RTCScene static_scene = impl_->static_scene;
  if (!static_scene && !dynamic.scene) return view;

  // Ray direction of pixel (u, v): world_R_optical * ((u - cx)/fx, (v - cy)/fy, 1),
  // so the hit distance t is the optical-axis depth z.
  const Eigen::Matrix3f world_R_optical =
      (world_T_camera.linear() * geometry::CameraRotationFromOptical()).cast<float>();
  const Eigen::Vector3f origin = world_T_camera.translation().cast<float>();
  const float tfar0 = static_cast<float>(max_range_m);

  tbb::parallel_for(
      tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        alignas(64) RTCRayHit16 rh;
        alignas(64) int valid[kPacket];
        for (int v = rows.begin(); v != rows.end(); ++v) {
          const float y_opt = static_cast<float>((v - k.cy) / k.fy);
          for (int u0 = 0; u0 < w; u0 += kPacket) {
            for (int i = 0; i < kPacket; ++i) {
              const int u = u0 + i;
              valid[i] = u < w ? -1 : 0;
              const Eigen::Vector3f d =
                  world_R_optical *
                  Eigen::Vector3f(static_cast<float>((u - k.cx) / k.fx), y_opt, 1.0f);
              rh.ray.org_x[i] = origin.x();
              rh.ray.org_y[i] = origin.y();
              rh.ray.org_z[i] = origin.z();
              rh.ray.dir_x[i] = d.x();
              rh.ray.dir_y[i] = d.y();
              rh.ray.dir_z[i] = d.z();
              rh.ray.tnear[i] = 0.0f;
              rh.ray.tfar[i] = tfar0;
              rh.ray.time[i] = 0.0f;
              rh.ray.mask[i] = 0xFFFFFFFFu;
              rh.ray.id[i] = static_cast<unsigned>(i);
              rh.ray.flags[i] = 0;
              rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
              rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
            }
            uint16_t label[kPacket];
            float nx[kPacket] = {}, ny[kPacket] = {}, nz[kPacket] = {};
            std::fill(label, label + kPacket, kLabelNone);
            if (static_scene) {
              rtcIntersect16(valid, static_scene, &context, &rh);
              for (int i = 0; i < kPacket; ++i) {
                if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
                label[i] = kLabelRoom;
                nx[i] = rh.hit.Ng_x[i];
                ny[i] = rh.hit.Ng_y[i];
                nz[i] = rh.hit.Ng_z[i];
                rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
              }
            }
            if (dynamic.scene) {
              // tfar now holds the room's hit distance: only nearer bodies count.
              rtcIntersect16(valid, dynamic.scene, &context, &rh);
              for (int i = 0; i < kPacket; ++i) {
                if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
                label[i] = static_cast<uint16_t>(kLabelFirstBody + rh.hit.geomID[i]);
                nx[i] = rh.hit.Ng_x[i];
                ny[i] = rh.hit.Ng_y[i];
                nz[i] = rh.hit.Ng_z[i];
              }
            }
            for (int i = 0; i < kPacket && u0 + i < w; ++i) {
              if (label[i] == kLabelNone) continue;
              const size_t idx = static_cast<size_t>(v) * w + u0 + i;
              view.depth.depth[idx] = rh.ray.tfar[i];
              const Eigen::Vector3f n(nx[i], ny[i], nz[i]);
              const Eigen::Vector3f d(rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i]);
              const float denom = n.norm() * d.norm();
              view.cos_incidence[idx] = denom > 0.0f ? std::abs(n.dot(d)) / denom : 0.0f;
              if (with_labels) view.labels[idx] = label[i];
            }
          }
        }
      });
  return view;
}

std::string DepthCameraOptions::validate() const {
  const auto& k = intrinsics;
  if (k.width <= 0 || k.height <= 0) return "intrinsics: width and height must be > 0";
  if (!(k.fx > 0.0 && k.fy > 0.0)) return "intrinsics: fx and fy must be > 0";
  if (!(min_depth_m > 0.0 && max_depth_m > min_depth_m))
    return "depth range must satisfy 0 < min_depth_m < max_depth_m";
  if (!(rate_hz > 0.0 && std::isfinite(rate_hz))) return "rate_hz must be > 0";
  if (!std::isfinite(phase_s)) return "phase_s must be finite";
  if (!(timestamp_jitter_s >= 0.0)) return "timestamp_jitter_s must be >= 0";
  if (!(end_time_s >= phase_s)) return "end_time_s must be >= phase_s";
  if (!world_T_camera.matrix().allFinite()) return "world_T_camera must be finite";
  return noise.validate();
}

SimulatedDepthCamera::SimulatedDepthCamera(std::shared_ptr<const DepthRenderer> renderer,
                                           std::shared_ptr<const SceneSource> scene,
                                           DepthCameraOptions options)
    : renderer_(std::move(renderer)),
      scene_(std::move(scene)),
      options_(std::move(options)) {
  if (const std::string problem = options_.validate(); !problem.empty())
    throw std::invalid_argument("DepthCameraOptions: " + problem);
  if (!renderer_ || !scene_)
    throw std::invalid_argument("SimulatedDepthCamera: renderer and scene required");
}

double SimulatedDepthCamera::next_timestamp_s() const {
  const double period = 1.0 / options_.rate_hz;
  double t = options_.phase_s + static_cast<double>(frame_index_) * period;
  if (options_.timestamp_jitter_s > 0.0) {
    // Box-Muller from the frame's hash; clamped so that frames stay ordered.
    const uint64_t h = detail::MixKey(options_.noise.seed ^ 0x7453696D436C6F63ULL,
                                      (static_cast<uint64_t>(options_.camera_id) << 40) ^
                                          static_cast<uint64_t>(frame_index_));
    const double u1 = detail::UnitFromHash(h);
    const double u2 = detail::UnitFromHash(detail::SplitMix64(h));
    const double g =
        std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    t += std::clamp(g * options_.timestamp_jitter_s, -0.4 * period, 0.4 * period);
  }
  return t > options_.end_time_s ? std::numeric_limits<double>::infinity() : t;
}

std::optional<DepthFrame> SimulatedDepthCamera::Next() {
  const double t = next_timestamp_s();
  if (!std::isfinite(t)) return std::nullopt;
  last_scene_ = scene_->At(t);
  RenderedView view = renderer_->Render(options_.world_T_camera, options_.intrinsics,
                                        last_scene_, options_.with_labels);
  const uint64_t key = (static_cast<uint64_t>(options_.camera_id) << 40) ^
                       static_cast<uint64_t>(frame_index_);
  DepthFrame frame;
  frame.camera_id = options_.camera_id;
  frame.timestamp_s = t;
  frame.world_T_camera = options_.world_T_camera;
  frame.intrinsics = options_.intrinsics;
  frame.image = ApplyKinectNoise(view, options_.noise, options_.min_depth_m,
                                 options_.max_depth_m, key);
  last_labels_ = std::move(view.labels);
  ++frame_index_;
  return frame;
}

}  // namespace vantage::runtime

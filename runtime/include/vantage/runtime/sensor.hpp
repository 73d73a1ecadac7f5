#pragma once
// Sensor-side extension points: depth images, timestamped frames, the
// DepthSensor that produces them (simulated via Embree, recorded, real Kinect)
// and the Detector that turns a frame into Detections. Implementations come
// with the simulator; tests can stand in naive ones.

#include <optional>
#include <vector>

#include "vantage/geometry/pinhole.hpp"
#include "vantage/geometry/pose.hpp"
#include "vantage/runtime/types.hpp"

namespace vantage::runtime {

// Row-major depth image. depth[v * width + u] is the optical-axis depth z (m)
// of pixel (u, v); 0 marks a missing measurement.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth;

  DepthImage() = default;
  DepthImage(int w, int h, float fill = 0.0f)
      : width(w), height(h), depth(static_cast<size_t>(w) * h, fill) {}

  float& at(int u, int v) { return depth[static_cast<size_t>(v) * width + u]; }
  float at(int u, int v) const { return depth[static_cast<size_t>(v) * width + u]; }
  bool Contains(int u, int v) const {
    return u >= 0 && v >= 0 && u < width && v < height;
  }
};

// One captured frame with everything needed to interpret it.
struct DepthFrame {
  int camera_id = 0;
  double timestamp_s = 0.0;
  // Body frame of geometry/pose.hpp (x forward); pixels live in the optical frame
  // (geometry::CameraRotationFromOptical converts).
  geometry::Pose world_T_camera = geometry::Pose::Identity();
  geometry::PinholeIntrinsics intrinsics;
  DepthImage image;
};

// A source of frames. Not thread-safe; one consumer.
class DepthSensor {
 public:
  virtual ~DepthSensor() = default;
  virtual int camera_id() const = 0;
  // The next frame, or nullopt when the stream has ended or the camera dropped
  // out for this period (the caller keeps polling).
  virtual std::optional<DepthFrame> Next() = 0;
};

// Per-camera detection (person skeleton head + facing, quadrotor blobs). May keep
// state across frames (e.g. the paper's minimum-depth background). Not
// thread-safe; one instance per camera.
class Detector {
 public:
  virtual ~Detector() = default;
  // Detections carry frame.camera_id and frame.timestamp_s.
  virtual std::vector<Detection> Detect(const DepthFrame& frame) = 0;
};

}  // namespace vantage::runtime

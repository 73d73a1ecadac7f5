#pragma once
// Occlusion queries against room geometry (world frame, m). Extension point: a
// naive reference stands in for Embree in tests.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "vantage/geometry/room.hpp"

namespace vantage::coverage {

// Both ends of every segment are shortened by this fraction of its length
// (tnear = eps, tfar = 1 - eps with direction = target - origin): a camera
// mounted on a wall surface and a point lying on a surface (<= 0.45 mm away for
// the Kinect's 4.5 m) do not occlude themselves.
inline constexpr float kSegmentEpsilon = 1e-4f;

class RayCaster {
 public:
  virtual ~RayCaster() = default;
  // For each i < n: occluded[i] = 1 when the segment origin -> (tx,ty,tz)[i],
  // shortened by kSegmentEpsilon at both ends, hits a triangle, else 0.
  // const => thread-safe.
  virtual void Occluded(const Eigen::Vector3f& origin, const float* tx, const float* ty,
                        const float* tz, size_t n, uint8_t* occluded) const = 0;
  virtual size_t num_triangles() const = 0;
};

// How EmbreeRayCaster hands rays to Embree (all give the same answers; the
// default is the fastest measured, docs/performance.md).
enum class EmbreeQuery {
  kPacket16,  // rtcOccluded16 on consecutive targets (coherent packets)
  kStream1M,  // rtcOccluded1M on chunks of 256 rays (Embree's ray streams)
  kSingle,    // rtcOccluded1 per ray (baseline)
};

struct EmbreeOptions {
  EmbreeQuery query = EmbreeQuery::kStream1M;  // ~10% faster than kPacket16 here
  bool robust = true;  // RTC_SCENE_FLAG_ROBUST: watertight, no leaks at shared edges
  std::string validate() const { return {}; }
};

// Embree 3: device and scene (high build quality) built once in the
// constructor, committed, then shared read-only (const => thread-safe). Rays:
// org = origin, dir = target - origin, tnear = kSegmentEpsilon,
// tfar = 1 - kSegmentEpsilon, coherent context. An empty mesh never occludes
// (no Embree call).
// Throws std::runtime_error when Embree fails, std::invalid_argument on bad
// triangle indices.
class EmbreeRayCaster : public RayCaster {
 public:
  explicit EmbreeRayCaster(const geometry::TriangleMesh& mesh_world,
                           const EmbreeOptions& options = {});
  ~EmbreeRayCaster() override;
  EmbreeRayCaster(const EmbreeRayCaster&) = delete;
  EmbreeRayCaster& operator=(const EmbreeRayCaster&) = delete;

  void Occluded(const Eigen::Vector3f& origin, const float* tx, const float* ty,
                const float* tz, size_t n, uint8_t* occluded) const override;
  size_t num_triangles() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Brute force: Moller-Trumbore in double over every triangle (closed triangle,
// t in [eps, 1 - eps]). The reference for tests; O(n * triangles).
class NaiveRayCaster : public RayCaster {
 public:
  explicit NaiveRayCaster(geometry::TriangleMesh mesh_world);
  void Occluded(const Eigen::Vector3f& origin, const float* tx, const float* ty,
                const float* tz, size_t n, uint8_t* occluded) const override;
  size_t num_triangles() const override { return mesh_.num_triangles(); }
  // One segment, double precision.
  bool SegmentOccluded(const Eigen::Vector3d& origin,
                       const Eigen::Vector3d& target) const;

 private:
  geometry::TriangleMesh mesh_;
};

}  // namespace vantage::coverage

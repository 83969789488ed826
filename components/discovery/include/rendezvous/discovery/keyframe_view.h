// One keyframe as another robot's object match verifies it (objects::Scene, Lazaro et al.
// IROS 2013 Sec. IV-C: hypotheses checked against what the robots' sensors saw): the camera
// pose, the depth subsampled to a coarse view (uint16 millimetres) and the keyframe's object
// segment (int16 millimetres, camera frame). What ObjectView_ carries.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rendezvous/discovery/cloud.h"
#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::discovery {

/// Limits every received view is checked against (ObjectView_ bounds).
inline constexpr std::size_t kMaxViewPixels = 76800;  // 320 x 240: a VGA camera at stride 2
inline constexpr std::size_t kMaxViewSegmentPoints = 2000;

struct KeyframeView {
  uint32_t robot = 0;
  uint64_t keyframe = 0;
  uint64_t stamp_ns = 0;
  int model = -1;                         ///< the model the segment joined, -1: none
  Pose3 T_odom_camera;                    ///< camera pose in the robot's odometry frame
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< pinhole of the view's pixels
  uint32_t stride = 1;                    ///< view pixel (u, v) = camera pixel (stride u, stride v)
  uint32_t width = 0, height = 0;         ///< view pixels
  std::vector<uint16_t> depth_mm;         ///< row-major, 0: no depth
  std::vector<int16_t> segment_mm;        ///< camera frame, x y z interleaved

  std::size_t NumSegmentPoints() const { return segment_mm.size() / 3; }
};

/// The view of an organised camera-frame cloud (`cloud`: every cloud_stride-th pixel of
/// `camera`'s image, NaN where there is no depth; the stride is recovered from the widths) at
/// view_stride camera pixels (a multiple of the cloud's stride): width = camera width /
/// view_stride, depth beyond max_depth_m dropped (0). The segment is thinned evenly to at most
/// kMaxViewSegmentPoints. Throws ValueError when the cloud is not organised on `camera`'s grid
/// or view_stride is not a multiple of its stride.
KeyframeView MakeKeyframeView(const Cloud& cloud, const CameraInfo& camera, int view_stride,
                              double max_depth_m, const std::vector<Eigen::Vector3f>& segment);

/// The view's pinhole camera (width x height, the view's intrinsics).
CameraInfo ViewCamera(const KeyframeView& v);
/// Depth in metres, row-major (0: none).
std::vector<float> DepthMetres(const KeyframeView& v);
/// The segment's points, camera frame, metres.
std::vector<Eigen::Vector3f> SegmentPoints(const KeyframeView& v);

/// Throws MessageError naming what is wrong: sizes that disagree or exceed the limits, a
/// non-finite or non-rigid pose, intrinsics that are not finite and positive, a zero stride.
void Validate(const KeyframeView& v);

/// Bytes of the view's payload (what the radio carries, without DDS headers).
std::size_t PayloadBytes(const KeyframeView& v);

/// Evenly thinned to at most n points (every (size / n)-th; n == 0 or size <= n: unchanged):
/// the thinning objects::BuildScene applies to segments.
std::vector<Eigen::Vector3f> ThinEvenly(const std::vector<Eigen::Vector3f>& points, std::size_t n);

}  // namespace rendezvous::discovery

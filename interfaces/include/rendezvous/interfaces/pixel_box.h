// An axis-aligned box in an image: what a detector reports and segmentation reads.
#pragma once

#include <Eigen/Core>

namespace rendezvous {

/// Image box in pixels, in the image coordinates (u right, v down) that CameraInfo::Project
/// gives. Half-open, [u_min, u_max) x [v_min, v_max): a pixel is in the box when the image
/// coordinates of its centre are. A box is empty unless u_min < u_max and v_min < v_max.
/// On the wire it is ObjectDetection_.box = {u_min, v_min, u_max, v_max}.
struct PixelBox {
  double u_min = 0, v_min = 0, u_max = 0, v_max = 0;

  double Width() const { return u_max - u_min; }
  double Height() const { return v_max - v_min; }
  bool Contains(const Eigen::Vector2d& uv) const {
    return uv.x() >= u_min && uv.x() < u_max && uv.y() >= v_min && uv.y() < v_max;
  }
};

}  // namespace rendezvous

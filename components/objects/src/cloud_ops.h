// Small PCL-free point-cloud operations shared by segmentation and alignment.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "point_index.h"

namespace rendezvous::objects {

using Points = std::vector<Eigen::Vector3f>;

/// The points with three finite coordinates.
Points FinitePoints(const Points& points);
/// One point per occupied voxel of side `leaf` (the voxel's centroid), in a deterministic
/// order. leaf <= 0 returns the input.
Points VoxelDownsample(const Points& points, double leaf);
/// Voxel-downsamples with growing leaves until at most max_points remain; *leaf_used is set.
Points DownsampleTo(const Points& points, double leaf, size_t max_points, double* leaf_used);
/// Length of the axis-aligned bounding box's diagonal (0 when empty).
double BoundingDiagonal(const Points& points);
Eigen::Vector3f Centroid(const Points& points);
/// Median distance from a point to its nearest other point (0 with fewer than 2 points).
double MedianSpacing(const Points& points, const PointIndex& index);

/// Unit normals from the PCA of the neighbours within radius (at least the 6 nearest). Points
/// whose neighbourhood is degenerate get the direction from the centroid.
Points EstimateNormals(const Points& points, const PointIndex& index, double radius);
/// Flips normals to point away from the cloud's centroid (closed or convex models).
void OrientOutward(const Points& points, Points* normals);
/// Flips each normal towards the side from which the surface is seen: the side along which a
/// ray from the point meets fewer other points (steps of `step` up to `length`); ties keep the
/// outward orientation. Handles thin parts (a table top's underside) that OrientOutward gets
/// wrong.
void OrientByRayEscape(const Points& points, const PointIndex& index, double step, double length,
                       Points* normals);
/// True when the segment from `from` to just before p (p a cloud point) passes within
/// `radius` of another cloud point (p is hidden from `from` by the cloud itself).
bool Occluded(const Eigen::Vector3f& p, const Eigen::Vector3f& from, const PointIndex& index,
              double radius, double max_length);
/// Flips normals to point towards a viewpoint (a sensor's view).
void OrientTowards(const Points& points, const Eigen::Vector3f& viewpoint, Points* normals);

}  // namespace rendezvous::objects

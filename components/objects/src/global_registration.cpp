// FPFH (Rusu et al., ICRA 2009) + SampleConsensusPrerejective (Buch et al., ICRA 2013).
#include "global_registration.h"

#include <pcl/features/fpfh.h>
#include <pcl/point_types.h>
#include <pcl/registration/sample_consensus_prerejective.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "rendezvous/interfaces/so3.h"

namespace rendezvous::objects {
namespace {

using PointN = pcl::PointNormal;
using NormalCloud = pcl::PointCloud<PointN>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

NormalCloud::Ptr ToCloud(const Points& p, const Points& n) {
  NormalCloud::Ptr c(new NormalCloud);
  c->resize(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    PointN& q = (*c)[i];
    q.x = p[i].x();
    q.y = p[i].y();
    q.z = p[i].z();
    q.normal_x = n[i].x();
    q.normal_y = n[i].y();
    q.normal_z = n[i].z();
  }
  return c;
}

Features::Ptr Fpfh(const NormalCloud::Ptr& cloud, double radius) {
  pcl::FPFHEstimation<PointN, PointN, pcl::FPFHSignature33> est;
  est.setInputCloud(cloud);
  est.setInputNormals(cloud);
  est.setSearchMethod(pcl::search::KdTree<PointN>::Ptr(new pcl::search::KdTree<PointN>));
  est.setRadiusSearch(radius);
  Features::Ptr f(new Features);
  est.compute(*f);
  // Points with too few neighbours get NaN histograms, which would poison the feature search.
  for (pcl::FPFHSignature33& s : *f) {
    for (float& v : s.histogram) {
      if (!std::isfinite(v)) v = 0.0f;
    }
  }
  return f;
}

}  // namespace

std::vector<Pose3> GlobalRegistrationCandidates(const Points& source, const Points& source_normals,
                                                const Points& target, const Points& target_normals,
                                                const GlobalRegistrationParams& params) {
  std::vector<std::pair<size_t, Pose3>> found;
  if (source.size() < 3 || target.size() < 3) return {};
  const NormalCloud::Ptr src = ToCloud(source, source_normals),
                         tgt = ToCloud(target, target_normals);
  const Features::Ptr f_src = Fpfh(src, params.feature_radius_m);
  const Features::Ptr f_tgt = Fpfh(tgt, params.feature_radius_m);
  for (int r = 0; r < params.restarts; ++r) {
    // PCL draws samples with std::rand: seed it so that results are reproducible.
    std::srand(static_cast<unsigned>(params.seed * 7919u + static_cast<uint64_t>(r)));
    pcl::SampleConsensusPrerejective<PointN, PointN, pcl::FPFHSignature33> align;
    align.setInputSource(src);
    align.setSourceFeatures(f_src);
    align.setInputTarget(tgt);
    align.setTargetFeatures(f_tgt);
    align.setMaximumIterations(params.iterations);
    align.setNumberOfSamples(3);
    align.setCorrespondenceRandomness(
        std::min<int>(params.correspondence_randomness, static_cast<int>(target.size())));
    align.setSimilarityThreshold(static_cast<float>(params.similarity));
    align.setMaxCorrespondenceDistance(params.max_correspondence_m);
    align.setInlierFraction(static_cast<float>(params.inlier_fraction));
    NormalCloud aligned;
    align.align(aligned);
    if (!align.hasConverged()) continue;
    const Eigen::Matrix4f T = align.getFinalTransformation();
    if (!T.allFinite()) continue;
    const Eigen::Matrix3d R_float = T.topLeftCorner<3, 3>().cast<double>();
    if (R_float.determinant() < 0) continue;
    // Re-orthonormalise: the float SVD result drifts slightly from SO(3).
    const Eigen::Matrix3d R = so3::Project(R_float);
    found.push_back({align.getInliers().size(), Pose3(R, T.topRightCorner<3, 1>().cast<double>())});
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<Pose3> out;
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

}  // namespace rendezvous::objects

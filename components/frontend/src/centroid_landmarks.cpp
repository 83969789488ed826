#include "rendezvous/frontend/centroid_landmarks.h"

#include <cmath>
#include <limits>

#include "quantiles.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/landmarks.h"

namespace rendezvous::frontend {

bool CentroidLandmarkParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  auto positive = [](double x) { return x > 0 && std::isfinite(x); };
  if (!positive(association_distance_m)) return fail("association_distance_m must be > 0");
  if (min_observations < 1) return fail("min_observations must be >= 1");
  if (!positive(position_sigma_floor_m)) return fail("position_sigma_floor_m must be > 0");
  if (!positive(single_observation_sigma_m)) return fail("single_observation_sigma_m must be > 0");
  if (!(extent_quantile >= 0 && extent_quantile < 0.5)) {
    return fail("extent_quantile must be in [0, 0.5)");
  }
  if (max_points < 1) return fail("max_points must be >= 1");
  return true;
}

CentroidLandmarkMap::CentroidLandmarkMap(const CentroidLandmarkParams& params) : params_(params) {
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError("landmarks", why);
}

std::size_t CentroidLandmarkMap::Add(std::size_t frame, const Pose3& T_world_camera,
                                     const BoxPoints& observation) {
  const Eigen::Vector3d centroid_world = T_world_camera * observation.centroid_camera;
  const std::size_t best =
      NearestWithinGate(landmarks_.size(), params_.association_distance_m, [&](std::size_t i) {
        return landmarks_[i].class_name == observation.class_name
                   ? (landmarks_[i].position_world - centroid_world).norm()
                   : std::numeric_limits<double>::infinity();
      });
  if (best == landmarks_.size()) {
    CentroidLandmark landmark;
    landmark.index = landmarks_.size();
    landmark.class_name = observation.class_name;
    landmarks_.push_back(landmark);
    points_world_.emplace_back();
    score_sum_.push_back(0.0);
    points_seen_.push_back(0);
  }
  CentroidLandmark& landmark = landmarks_[best];
  landmark.frames.push_back(frame);
  landmark.centroids_world.push_back(centroid_world);
  score_sum_[best] += observation.score;
  // Reservoir sampling (Vitter, ACM TOMS 1985, algorithm R) keeps a uniform sample of every
  // observation's points, with a fixed seed so runs repeat.
  auto& points = points_world_[best];
  for (const auto& p : observation.points_camera) {
    const std::size_t seen = points_seen_[best]++;
    if (points.size() < params_.max_points) {
      points.push_back(T_world_camera * p);
    } else {
      const std::size_t slot = static_cast<std::size_t>(rng_() % (seen + 1));
      if (slot < points.size()) points[slot] = T_world_camera * p;
    }
  }
  landmark.mean_score = score_sum_[best] / static_cast<double>(landmark.frames.size());
  Update(&landmark, &points);
  return best;
}

void CentroidLandmarkMap::Update(CentroidLandmark* landmark,
                                 std::vector<Eigen::Vector3d>* points) const {
  const PointStatistics stats = Statistics(landmark->centroids_world);
  const double n = static_cast<double>(stats.count);
  landmark->position_world = stats.mean;
  if (stats.count > 1) {
    landmark->scatter = stats.SampleCovariance();
    const double f = params_.position_sigma_floor_m;
    landmark->covariance = landmark->scatter / n + f * f * Eigen::Matrix3d::Identity();
  } else {
    landmark->scatter.setZero();
    const double s = params_.single_observation_sigma_m;
    landmark->covariance = s * s * Eigen::Matrix3d::Identity();
  }
  if (!points->empty()) {
    std::vector<Eigen::Vector3d> copy = *points;
    landmark->extent_world_m = internal::QuantileExtent(copy, params_.extent_quantile);
  }
}

std::vector<CentroidLandmark> CentroidLandmarkMap::Confirmed() const {
  std::vector<CentroidLandmark> out;
  for (const auto& l : landmarks_) {
    if (static_cast<int>(l.frames.size()) >= params_.min_observations) out.push_back(l);
  }
  return out;
}

}  // namespace rendezvous::frontend

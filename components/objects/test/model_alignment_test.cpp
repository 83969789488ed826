// AlignModel and ObjectObjectMatch on synthetic clouds: boxes and cylinders seen from a
// viewpoint, wrong models, degenerate input.
#include "rendezvous/objects/model_alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::objects {
namespace {

using Points = std::vector<Eigen::Vector3f>;
using T = ModelAlignmentTermination;

// Points on the surface of a box of full sizes `size` centred at the origin, `spacing` apart.
Points BoxSurface(const Eigen::Vector3d& size, double spacing) {
  Points out;
  const Eigen::Vector3d h = 0.5 * size;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (double s : {-1.0, 1.0}) {
      for (double u = -h[a]; u <= h[a] + 1e-9; u += spacing) {
        for (double v = -h[b]; v <= h[b] + 1e-9; v += spacing) {
          Eigen::Vector3d p;
          p[axis] = s * h[axis];
          p[a] = u;
          p[b] = v;
          out.push_back(p.cast<float>());
        }
      }
    }
  }
  return out;
}

// An upright cylinder (axis z) of diameter d and height h, with caps.
Points CylinderSurface(double d, double h, double spacing) {
  Points out;
  const double r = 0.5 * d;
  const int n = static_cast<int>(std::ceil(2 * M_PI * r / spacing));
  for (double z = -0.5 * h; z <= 0.5 * h + 1e-9; z += spacing) {
    for (int k = 0; k < n; ++k)
      out.emplace_back(r * std::cos(2 * M_PI * k / n), r * std::sin(2 * M_PI * k / n), z);
  }
  for (double x = -r; x <= r; x += spacing) {
    for (double y = -r; y <= r; y += spacing) {
      if (x * x + y * y > r * r) continue;
      out.emplace_back(x, y, 0.5 * h);
      out.emplace_back(x, y, -0.5 * h);
    }
  }
  return out;
}

// Outward normal of a box face (the dominant coordinate relative to the half sizes) or of a
// cylinder (radial on the side, +-z on the caps).
Eigen::Vector3d OutwardNormal(const Eigen::Vector3f& p, const Eigen::Vector3d& half,
                              bool cylinder) {
  const Eigen::Vector3d q = p.cast<double>();
  if (cylinder) {
    if (std::abs(std::abs(q.z()) - half.z()) < 1e-6)
      return Eigen::Vector3d(0, 0, q.z() > 0 ? 1 : -1);
    return Eigen::Vector3d(q.x(), q.y(), 0).normalized();
  }
  Eigen::Index i;
  q.cwiseQuotient(half).cwiseAbs().maxCoeff(&i);
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[i] = q[i] > 0 ? 1 : -1;
  return n;
}

// What a sensor at the origin sees of a convex model (half sizes `half`) placed by
// T_scene_model: the points facing the origin, with Gaussian noise.
Points View(const Points& model, const Pose3& T_scene_model, double noise, uint64_t seed,
            const Eigen::Vector3d& half, bool cylinder = false) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  Points out;
  for (const Eigen::Vector3f& p : model) {
    const Eigen::Vector3d q = T_scene_model * p.cast<double>();
    const Eigen::Vector3d nn = OutwardNormal(p, half, cylinder);
    if ((T_scene_model.R * nn).dot(-q) <= 0.05 * q.norm()) continue;
    out.push_back((q + Eigen::Vector3d(n(rng), n(rng), n(rng))).cast<float>());
  }
  return out;
}

// A camera looking along +z at an upright object: the object's z is the camera's -y.
Pose3 ObjectInCamera(double yaw, const Eigen::Vector3d& t) {
  Eigen::Matrix3d R_camera_upright;
  R_camera_upright << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // object x -> camera x, z -> -y
  return Pose3(
      R_camera_upright * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), t);
}

double RotationErrorDeg(const Pose3& a, const Pose3& b) {
  return Eigen::AngleAxisd(a.R.transpose() * b.R).angle() * 180 / M_PI;
}

InitialGuess UprightGuess(const Points& scene) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : scene) c += p.cast<double>();
  InitialGuess g;
  g.T_scene_model = ObjectInCamera(0.0, c / scene.size());
  return g;
}

std::string Describe(const ModelAlignmentSummary& a) {
  return "fitness " + std::to_string(a.fitness_rmse_m) + " inliers " +
         std::to_string(a.inlier_ratio) + " coverage " + std::to_string(a.model_coverage) +
         " points " + std::to_string(a.scene_points);
}

TEST(ModelAlignmentParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(ModelAlignmentParams().IsValid(&why)) << why;
}

TEST(ModelAlignmentParams, InvalidFieldIsNamed) {
  ModelAlignmentParams p;
  p.min_inlier_ratio = 1.5;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("min_inlier_ratio"), std::string::npos) << why;
  try {
    AlignModel(BoxSurface({0.4, 0.4, 0.4}, 0.05), BoxSurface({0.4, 0.4, 0.4}, 0.05), p);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "align.min_inlier_ratio");
  }
}

TEST(AlignModel, GuidedBoxViewIsAlignedUpToSymmetry) {
  const Points model = BoxSurface({0.6, 0.4, 0.4}, 0.03);
  const Pose3 truth = ObjectInCamera(0.5, {0.3, 0.2, 2.5});
  const Points scene = View(model, truth, 0.005, 1, {0.3, 0.2, 0.2});
  ModelAlignmentParams p;
  p.use_global = false;
  const ModelAlignmentSummary a = AlignModel(model, scene, p, UprightGuess(scene));
  ASSERT_EQ(a.termination, T::kAligned) << a.message;
  EXPECT_LT((a.T_scene_model.t - truth.t).norm(), 0.02);
  // The box is symmetric under a half turn about its z.
  const Pose3 flipped =
      truth * Pose3(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                    Eigen::Vector3d::Zero());
  EXPECT_LT(std::min(RotationErrorDeg(a.T_scene_model, truth),
                     RotationErrorDeg(a.T_scene_model, flipped)),
            2.0);
  EXPECT_GT(a.model_coverage, 0.8);
  EXPECT_LT(a.fitness_rmse_m, 0.01);
  EXPECT_GT(a.inlier_ratio, 0.9);
}

TEST(AlignModel, GlobalAlignmentWithoutGuess) {
  // An asymmetric model (box with a post) seen in full from an arbitrary pose.
  Points model = BoxSurface({0.5, 0.3, 0.2}, 0.02);
  for (const Eigen::Vector3f& p : BoxSurface({0.06, 0.06, 0.3}, 0.02))
    model.push_back(p + Eigen::Vector3f(0.15, 0.05, 0.25));
  const Pose3 truth(
      Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix(),
      Eigen::Vector3d(0.5, -0.2, 1.5));
  Points scene;
  for (const Eigen::Vector3f& p : model) scene.push_back((truth * p.cast<double>()).cast<float>());
  const ModelAlignmentSummary a = AlignModel(model, scene);
  ASSERT_EQ(a.termination, T::kAligned) << a.message << " " << Describe(a);
  EXPECT_LT((a.T_scene_model.t - truth.t).norm(), 0.01);
  EXPECT_LT(RotationErrorDeg(a.T_scene_model, truth), 2.0);
}

TEST(AlignModel, InformationIsSymmetricPositiveDefinite) {
  const Points model = BoxSurface({0.6, 0.4, 0.4}, 0.03);
  const Points scene = View(model, ObjectInCamera(0.3, {0, 0.1, 2.0}), 0.005, 2, {0.3, 0.2, 0.2});
  ModelAlignmentParams p;
  p.use_global = false;
  const ModelAlignmentSummary a = AlignModel(model, scene, p, UprightGuess(scene));
  ASSERT_TRUE(a.information.allFinite());
  EXPECT_LT((a.information - a.information.transpose()).norm(), 1e-9 * a.information.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6>(a.information).eigenvalues().minCoeff(), 0.0);
  // Many points at ~1 cm: translation far better known than the weak prior.
  EXPECT_GT(a.information(0, 0), 100.0);
}

TEST(AlignModel, BoxModelOnCylinderSegmentIsRejected) {
  const Points cylinder = CylinderSurface(0.4, 0.6, 0.02);
  const Points scene =
      View(cylinder, ObjectInCamera(0.0, {0, 0.1, 2.0}), 0.003, 3, {0.2, 0.2, 0.3}, true);
  ModelAlignmentParams p;
  p.use_global = false;
  const ModelAlignmentSummary a =
      AlignModel(BoxSurface({0.6, 0.4, 0.4}, 0.03), scene, p, UprightGuess(scene));
  EXPECT_NE(a.termination, T::kAligned) << Describe(a);
  EXPECT_FALSE(a.message.empty());
  // And the right model is accepted on the same segment.
  const ModelAlignmentSummary b = AlignModel(cylinder, scene, p, UprightGuess(scene));
  EXPECT_EQ(b.termination, T::kAligned) << b.message;
}

TEST(AlignModel, LargerModelOnSmallSegmentIsRejected) {
  const Points small = BoxSurface({0.3, 0.3, 0.3}, 0.02);
  const Points scene = View(small, ObjectInCamera(0.4, {0, 0, 2.0}), 0.003, 4, {0.15, 0.15, 0.15});
  ModelAlignmentParams p;
  p.use_global = false;
  const ModelAlignmentSummary a =
      AlignModel(BoxSurface({0.8, 0.4, 1.2}, 0.03), scene, p, UprightGuess(scene));
  EXPECT_EQ(a.termination, T::kLowModelCoverage) << a.message << " " << Describe(a);
  EXPECT_NE(a.message.find("coverage"), std::string::npos) << a.message;
}

TEST(AlignModel, DegenerateInputEndsWithTooFewPoints) {
  const Points model = BoxSurface({0.4, 0.4, 0.4}, 0.05);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Points> scenes = {
      {},
      Points(50, Eigen::Vector3f(nan, nan, nan)),
      {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0.1f, 0, 1), Eigen::Vector3f(0, 0.1f, 1)},
      Points(30, Eigen::Vector3f(0, 0, 1)),  // one point repeated: one voxel
  };
  for (const Points& scene : scenes) {
    for (bool guided : {false, true}) {
      std::optional<InitialGuess> g;
      if (guided) g = InitialGuess{};
      const ModelAlignmentSummary a = AlignModel(model, scene, ModelAlignmentParams(), g);
      EXPECT_EQ(a.termination, T::kTooFewPoints) << a.message;
      EXPECT_FALSE(a.message.empty());
      EXPECT_TRUE(a.information.allFinite());
      EXPECT_TRUE(a.T_scene_model.R.allFinite());
    }
  }
  EXPECT_EQ(AlignModel({}, model).termination, T::kTooFewPoints);
  EXPECT_EQ(AlignModel(Points(20, Eigen::Vector3f(nan, 0, 0)), model).termination,
            T::kTooFewPoints);
}

TEST(AlignModel, ModelWithoutExtentEndsWithNoExtent) {
  const ModelAlignmentSummary a =
      AlignModel(Points(20, Eigen::Vector3f(0.1f, 0, 0)), BoxSurface({0.4, 0.4, 0.4}, 0.05));
  EXPECT_EQ(a.termination, T::kNoExtent);
  EXPECT_EQ(a.message, "model has no extent");
}

TEST(AlignModel, NonFiniteGuessEndsWithInvalidGuess) {
  const Points model = BoxSurface({0.4, 0.4, 0.4}, 0.05);
  InitialGuess bad;
  bad.T_scene_model.t.x() = std::numeric_limits<double>::infinity();
  const ModelAlignmentSummary a = AlignModel(model, model, ModelAlignmentParams(), bad);
  EXPECT_EQ(a.termination, T::kInvalidGuess);
  EXPECT_NE(a.message.find("guess"), std::string::npos);
}

// A guided box view that passes every test with the defaults: each test below tightens one.
struct GuidedBox {
  Points model = BoxSurface({0.6, 0.4, 0.4}, 0.03);
  Pose3 truth = ObjectInCamera(0.5, {0.3, 0.2, 2.5});
  Points scene = View(model, truth, 0.005, 1, {0.3, 0.2, 0.2});
  ModelAlignmentParams params;
  GuidedBox() { params.use_global = false; }
  ModelAlignmentSummary Align() const {
    return AlignModel(model, scene, params, UprightGuess(scene));
  }
};

TEST(AlignModel, TightFitnessLimitEndsWithHighFitnessRmse) {
  GuidedBox box;
  ASSERT_EQ(box.Align().termination, T::kAligned);
  box.params.max_fitness_rmse_m = 1e-6;  // below the 5 mm noise
  const ModelAlignmentSummary a = box.Align();
  EXPECT_EQ(a.termination, T::kHighFitnessRmse) << a.message;
  EXPECT_NE(a.message.find("fitness RMSE"), std::string::npos) << a.message;
}

TEST(AlignModel, OutliersEndWithLowInlierRatio) {
  GuidedBox box;
  // Half as many points again, scattered 0.5 m behind the box: explained by no pose.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  const size_t n = box.scene.size() / 2;
  for (size_t k = 0; k < n; ++k) box.scene.emplace_back(u(rng) + 0.3, u(rng) + 0.2, 3.3 + u(rng));
  const ModelAlignmentSummary a = box.Align();
  EXPECT_EQ(a.termination, T::kLowInlierRatio) << a.message << " " << Describe(a);
  EXPECT_LT(a.inlier_ratio, box.params.min_inlier_ratio);
}

TEST(AlignModel, ZeroTiltLimitEndsWithTiltedFromGuess) {
  GuidedBox box;
  box.params.max_tilt_from_guess_rad = 0.0;  // ICP on noisy points always tilts a little
  const ModelAlignmentSummary a = box.Align();
  EXPECT_EQ(a.termination, T::kTiltedFromGuess) << a.message;
}

TEST(AlignModel, FewExplainedPointsEndWithTooFewInliers) {
  GuidedBox box;
  // A wide wall of points where the box should be: the box explains only a patch of it.
  box.scene.clear();
  for (double x = -1.5; x <= 1.5; x += 0.05) {
    for (double y = -1.0; y <= 1.0; y += 0.05) box.scene.emplace_back(x, y, 2.5);
  }
  box.params.min_scene_points = 400;
  box.params.max_scene_points = 4000;
  const ModelAlignmentSummary a = box.Align();
  EXPECT_EQ(a.termination, T::kTooFewInliers) << a.message << " " << Describe(a);
}

TEST(AlignModel, ScatteredSceneWithoutGuessEndsWithNoHypothesis) {
  // No guess, so only RANSAC proposes poses; a uniform scatter has no surface a box fits, and
  // with a near-exact edge-length similarity test RANSAC accepts no sample.
  const Points model = BoxSurface({0.5, 0.3, 0.2}, 0.02);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  Points scene;
  for (int k = 0; k < 2000; ++k) scene.emplace_back(u(rng), u(rng), 2.0f + u(rng));
  ModelAlignmentParams params;
  params.ransac_similarity = 0.9999;
  params.ransac_iterations = 200;
  const ModelAlignmentSummary a = AlignModel(model, scene, params);
  EXPECT_EQ(a.termination, T::kNoHypothesis) << a.message << " " << Describe(a);
  EXPECT_NE(a.message.find("RANSAC"), std::string::npos) << a.message;
  EXPECT_TRUE(a.information.allFinite());
}

TEST(AlignModel, TerminationNames) {
  EXPECT_EQ(ToString(T::kAligned), "aligned");
  EXPECT_EQ(ToString(T::kLowModelCoverage), "low_model_coverage");
}

TEST(ObjectObjectMatch, SameObjectInTwoFramesMatches) {
  Points a = BoxSurface({0.5, 0.3, 0.2}, 0.02);
  for (const Eigen::Vector3f& p : BoxSurface({0.06, 0.06, 0.3}, 0.02))
    a.push_back(p + Eigen::Vector3f(0.15, 0.05, 0.25));
  const Pose3 T_a_b(
      Eigen::AngleAxisd(1.2, Eigen::Vector3d(0.1, 0.2, 1).normalized()).toRotationMatrix(),
      Eigen::Vector3d(0.2, -0.3, 0.1));
  Points b;
  for (const Eigen::Vector3f& p : a)
    b.push_back((T_a_b.Inverse() * p.cast<double>()).cast<float>());
  const ObjectMatchSummary m = ObjectObjectMatch(a, b);
  ASSERT_TRUE(m.matched()) << m.message;
  EXPECT_TRUE(m.message.empty());
  EXPECT_LT((m.T_a_b.t - T_a_b.t).norm(), 0.01);
  EXPECT_LT(RotationErrorDeg(m.T_a_b, T_a_b), 2.0);
  EXPECT_GT(m.overlap, 0.9);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6>(m.information).eigenvalues().minCoeff(), 0.0);
}

TEST(ObjectObjectMatch, DifferentObjectsDoNotMatch) {
  const ObjectMatchSummary m =
      ObjectObjectMatch(BoxSurface({0.6, 0.4, 0.4}, 0.02), CylinderSurface(0.4, 0.6, 0.02));
  EXPECT_FALSE(m.matched()) << "fitness " << m.fitness_rmse_m << " overlap " << m.overlap;
  EXPECT_FALSE(m.message.empty());
  const ObjectMatchSummary small =
      ObjectObjectMatch(BoxSurface({0.8, 0.4, 1.2}, 0.02), BoxSurface({0.3, 0.3, 0.3}, 0.02));
  EXPECT_FALSE(small.matched());
  // A large box against a small one overlaps too little, whatever the fit.
  EXPECT_EQ(small.termination, ObjectMatchTermination::kLowOverlap) << small.message;
}

TEST(ObjectObjectMatch, DegenerateModelsEndWithTooFewPointsOrNoExtent) {
  const Points box = BoxSurface({0.4, 0.4, 0.4}, 0.05);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(ObjectObjectMatch({}, box).termination, ObjectMatchTermination::kTooFewPoints);
  EXPECT_EQ(ObjectObjectMatch(box, Points(50, Eigen::Vector3f(nan, 0, 0))).termination,
            ObjectMatchTermination::kTooFewPoints);
  const ObjectMatchSummary point =
      ObjectObjectMatch(Points(50, Eigen::Vector3f(1, 2, 3)), Points(50, Eigen::Vector3f(1, 2, 3)));
  EXPECT_EQ(point.termination, ObjectMatchTermination::kNoExtent) << point.message;
  EXPECT_TRUE(point.information.allFinite());
}

TEST(ObjectObjectMatch, TightFitnessLimitEndsWithHighFitnessRmse) {
  // The same box with 3 mm of noise on one copy: it overlaps fully, but its RMSE can not reach
  // a micrometre.
  const Points a = BoxSurface({0.5, 0.3, 0.2}, 0.02);
  std::mt19937_64 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.003f);
  Points b;
  for (const Eigen::Vector3f& p : a)
    b.push_back(p + Eigen::Vector3f(noise(rng), noise(rng), noise(rng)));
  ModelAlignmentParams params;
  params.max_fitness_rmse_m = 1e-6;
  const ObjectMatchSummary m = ObjectObjectMatch(a, b, params);
  EXPECT_EQ(m.termination, ObjectMatchTermination::kHighFitnessRmse) << m.message;
  EXPECT_NE(m.message.find("fitness RMSE"), std::string::npos) << m.message;
}

TEST(ObjectObjectMatch, TerminationNames) {
  EXPECT_EQ(ToString(ObjectMatchTermination::kMatched), "matched");
  EXPECT_EQ(ToString(ObjectMatchTermination::kLowOverlap), "low_overlap");
  EXPECT_EQ(ToString(ObjectMatchTermination::kAmbiguous), "ambiguous");
}

}  // namespace
}  // namespace rendezvous::objects

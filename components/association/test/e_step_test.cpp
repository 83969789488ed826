#include "rendezvous/association/e_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "brute_force.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::association {
namespace {

// A tiny keyframe: 3 detections, 3 visible landmarks, classes and box-centre Gaussians.
struct TinyKeyframe {
  Eigen::MatrixXd a;
  Eigen::VectorXd c;
};

TinyKeyframe MakeTiny() {
  const DetectorModel model = DetectorModel::Uniform(3, 0.8);
  const EStepParams params;
  const Eigen::Matrix2d cov = Eigen::Vector2d(25.0, 36.0).asDiagonal();
  const Eigen::Vector2d z[3] = {{100, 100}, {108, 102}, {300, 200}};
  const int detected[3] = {0, 0, 1};
  const double score[3] = {0.9, 0.6, 0.7};
  const Eigen::Vector2d predicted[3] = {{103, 101}, {99, 104}, {295, 190}};
  Eigen::VectorXd posterior[3] = {Eigen::Vector3d(0.8, 0.1, 0.1), Eigen::Vector3d(0.6, 0.3, 0.1),
                                  Eigen::Vector3d(0.2, 0.7, 0.1)};
  TinyKeyframe t{Eigen::MatrixXd::Zero(3, 3), Eigen::VectorXd(3)};
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 3; ++j) {
      double chi2 = 0;
      const double g = GaussianDensity2(z[k] - predicted[j], cov, &chi2);
      if (chi2 <= params.gate_chi2) {
        t.a(k, j) = g * model.ClassLikelihood(detected[k], score[k], posterior[j]);
      }
    }
    t.c[k] = std::exp(-0.5 * params.new_landmark_chi2) / (2 * M_PI * std::sqrt(cov.determinant())) *
             model.ClutterLikelihood(score[k]);
  }
  return t;
}

TEST(EStep, WeightsSumToOneAndMatchEnumeration) {
  const TinyKeyframe t = MakeTiny();
  const KeyframeWeights w = ComputeKeyframeWeights(t.a, t.c);
  ASSERT_EQ(w.w.rows(), 3);
  ASSERT_EQ(w.w.cols(), 4);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(w.w.row(k).sum(), 1.0, 1e-12);
  EXPECT_LT((w.w - testing::BruteMarginals(t.a, t.c)).cwiseAbs().maxCoeff(), 1e-12);
  // Detections 0 and 1 compete for landmarks 0 and 1; detection 2 is alone with landmark 2.
  EXPECT_EQ(w.blocks, 2);
  EXPECT_EQ(w.largest_block, 2);
  EXPECT_EQ(w.approximate_blocks, 0);
  EXPECT_GT(w.w(2, 2), 0.5);
}

TEST(EStep, DetectionOutsideEveryGateIsNew) {
  Eigen::MatrixXd a(2, 2);
  a << 0.5, 0.0, 0.0, 0.0;
  const KeyframeWeights w = ComputeKeyframeWeights(a, Eigen::Vector2d(0.1, 0.1));
  EXPECT_DOUBLE_EQ(w.w(1, 2), 1.0);
  EXPECT_NEAR(w.w(0, 0), 0.5 / 0.6, 1e-12);
}

TEST(EStep, LargeBlocksUseTheApproximation) {
  const TinyKeyframe t = MakeTiny();
  EStepParams params;
  params.max_exact_size = 1;
  const KeyframeWeights w = ComputeKeyframeWeights(t.a, t.c, params);
  EXPECT_EQ(w.approximate_blocks, 1);
  // K = 200 covers every association of the tiny case: same weights.
  EXPECT_LT((w.w - testing::BruteMarginals(t.a, t.c)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(EStep, ClassPosteriorDecidesBetweenEqualGeometry) {
  const DetectorModel model = DetectorModel::Uniform(2, 0.9);
  const double chair = model.ClassLikelihood(0, 0.8, Eigen::Vector2d(0.95, 0.05));
  const double table = model.ClassLikelihood(0, 0.8, Eigen::Vector2d(0.05, 0.95));
  Eigen::MatrixXd a(1, 2);
  a << chair, table;
  const KeyframeWeights w = ComputeKeyframeWeights(a, Eigen::VectorXd::Constant(1, 1e-3));
  EXPECT_GT(w.w(0, 0), 0.85);
  EXPECT_GT(w.w(0, 0), 5 * w.w(0, 1));
}

TEST(EStep, BadInputIsNamed) {
  const DetectorModel model = DetectorModel::Uniform(3, 0.8);
  try {
    model.ClassLikelihood(5, 0.5, Eigen::Vector3d(1, 0, 0) / 1.0);
    FAIL() << "no throw";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("class 5 unknown"), std::string::npos) << e.what();
  }
  EXPECT_THROW(model.ClassLikelihood(0, 0.5, Eigen::Vector2d(1, 0)), ValueError);
  EXPECT_THROW(ComputeKeyframeWeights(Eigen::MatrixXd::Ones(2, 2), Eigen::VectorXd::Ones(3)),
               ValueError);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Ones(1, 1);
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ComputeKeyframeWeights(nan, Eigen::VectorXd::Ones(1)), ValueError);
  EXPECT_THROW(GaussianDensity2(Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero()), ValueError);
}

TEST(EStepParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(EStepParams{}.IsValid(&why)) << why;
  EXPECT_TRUE(DetectorModel::Uniform(4, 0.7).IsValid(&why)) << why;
}

TEST(DetectorModel, FromParams) {
  const DetectorModel uniform = DetectorModel::FromParams(ParamNode::Parse("num_classes: 3"));
  EXPECT_DOUBLE_EQ(uniform.confusion(1, 1), 0.9);
  EXPECT_DOUBLE_EQ(uniform.confusion(0, 1), 0.05);
  const DetectorModel given = DetectorModel::FromParams(
      ParamNode::Parse("num_classes: 2\nconfusion: [0.8, 0.3, 0.2, 0.7]\nuse_score: false"));
  EXPECT_DOUBLE_EQ(given.confusion(0, 1), 0.3);  // p(detected 0 | true 1)
  EXPECT_FALSE(given.use_score);
  try {
    DetectorModel::FromParams(ParamNode::Parse("num_classes: 2\nconfusion: [0.8, 0.3, 0.2]"));
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("confusion"), std::string::npos) << e.what();
  }
  try {
    DetectorModel::FromParams(ParamNode::Parse("num_classes: 2\nconfusion: [0.8, 0.3, 0.3, 0.7]"));
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("column 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DetectorModel::FromParams(ParamNode::Parse("confusion: [1]")), ConfigError);
}

TEST(EStepParams, BadFieldIsNamed) {
  try {
    EStepParams::FromParams(ParamNode::Parse("gate_chi2: -1"));
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gate_chi2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(EStepParams::FromParams(ParamNode::Parse("gate: 3")), ConfigError);
  DetectorModel bad = DetectorModel::Uniform(2, 0.8);
  bad.confusion(0, 0) = 0.5;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("column 0"), std::string::npos) << why;
}

}  // namespace
}  // namespace rendezvous::association

// Semantic SLAM with probabilistic data association (Bowman, Atanasov, Daniilidis, Pappas,
// "Probabilistic data association for semantic SLAM", ICRA 2017): expectation maximisation over
// keyframe poses and point landmarks, the association weights and landmark classes latent; and
// a hard-association baseline (maximum likelihood with gating, Hungarian per keyframe) solved
// by the same optimisation. DDS-free: a mapper adds keyframes and calls Solve.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "rendezvous/association/e_step.h"
#include "rendezvous/association/measurement.h"
#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::association {

enum class Method {
  kEm,    ///< "em": soft weights from the E step, recomputed every iteration
  kHard,  ///< "hard": one association per detection, decided when its keyframe is added
};
std::string ToString(Method method);
/// Throws ConfigError naming `field` for anything but "em" or "hard".
Method MethodFromString(const std::string& text, const std::string& field = "method");

struct SemanticSlamParams {
  Method method = Method::kEm;
  EStepParams e_step;  ///< gating, new-landmark likelihood, exact/approximate permanents
  /// Sigma of a box centre per image axis as a fraction of the box's width / height.
  double box_sigma_fraction = 0.1;
  double min_box_sigma_px = 1.0;  ///< floor of that sigma, pixels
  /// A box that reaches the image border (within 1 px) is cut off there: its centre is not the
  /// object's along that axis, by up to the hidden part. That axis's sigma becomes at least this
  /// fraction of the box's size. 0: truncated boxes are treated as any other.
  double truncated_box_sigma_fraction = 0.0;
  /// A landmark is a candidate for a keyframe's boxes when it projects into the image grown by
  /// this fraction of its width and height on every side: an object cut off by the image border
  /// can have its centre outside the image. The gate decides among the candidates. 0: the image.
  double visibility_margin_fraction = 0.0;
  /// Uncertainty of a landmark's position in the gate and the E step's likelihoods, metres:
  /// the innovation covariance is R + sigma^2 / max(1, support) J_l J_l^T + J_x P J_x^T (J_l,
  /// J_x: the prediction's Jacobians with respect to the landmark and the pose; support: the
  /// largest sum of the landmark's weights so far, so the gate only narrows and cannot
  /// oscillate with the weights; P: the odometry covariance accumulated since the last M
  /// step), so a landmark seen from one view (its depth from one noisy depth reading) still
  /// gates with its next detections, a well-observed one is as sharp as its measurements, and
  /// a keyframe placed by odometry alone is gated with its heading's uncertainty. The M step
  /// uses R alone.
  double landmark_sigma_m = 0.3;
  /// After each M step, two landmarks of one class closer than this become one (their weights
  /// add up): duplicates started before the map had settled. 0: never. Metres.
  double merge_distance_m = 0.25;
  /// Per class (empty: none): the least distance between the centres of two objects of the
  /// class, metres, e.g. the smaller horizontal size of its bounding box (solid objects do not
  /// overlap). Two landmarks of the class closer than this (and merge_distance_m) are one.
  std::vector<double> class_min_separation_m;
  /// Detections with a depth factor (Detection::depth_sigma_m): squared Mahalanobis distance
  /// of the depth above which a pair is impossible, and at which the new/clutter likelihood's
  /// depth density is taken (as e_step.new_landmark_chi2 for the box). Default: 99 % of
  /// chi-square with 1 dof.
  double depth_gate_chi2 = 6.63;
  /// Depth of a new landmark along its ray when the detection carries none, metres.
  double default_depth_m = 5.0;
  /// "em": a detection inside some gate still starts a new landmark when its new/clutter
  /// weight exceeds this (it fits no landmark well, or loses the competition for it).
  double new_landmark_probability = 0.6;
  int max_em_iterations = 20;       ///< E-M rounds of Solve
  double weight_tolerance = 1e-3;   ///< converged: no weight changed by more than this ...
  double state_tolerance_m = 1e-3;  ///< ... and no landmark or pose moved more than this, m
  int max_solver_iterations = 15;   ///< Levenberg-Marquardt iterations per M step
  double min_weight = 1e-4;         ///< semantic factors with a smaller weight are left out
  /// The semantic factors of a landmark whose support (the largest sum of its weights so far)
  /// is below this are left out of the M step: a landmark seen once constrains nothing but
  /// itself (a box does not observe its depth), and one started by a false positive must not
  /// move the map. 0: every landmark takes part.
  double min_landmark_support = 2.0;
  /// Weak prior pulling each landmark towards its first estimate, metres: keeps a landmark
  /// seen from one keyframe (depth unobserved by a box) or by weight-0 detections well posed.
  double landmark_prior_sigma_m = 30.0;
  /// Range-bearing landmarks: sigma of a prior on the height z = 0 (unobserved), metres.
  double planar_height_sigma_m = 0.01;
  /// Sigma of the prior fixing the first keyframe's pose (the map's gauge), m and rad.
  double first_pose_sigma = 1e-6;

  bool IsValid(std::string* why) const;
  /// Fields above by name, `e_step` a section; throws ConfigError naming the bad field.
  static SemanticSlamParams FromParams(const ParamNode& node);
};

struct LandmarkEstimate {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world frame, metres
  int class_id = 0;                                    ///< argmax of the class posterior
  Eigen::VectorXd class_posterior;                     ///< p(class | detections, weights)
  double support = 0.0;  ///< sum of the weights of every detection on it
  int detections = 0;    ///< detections whose most likely association it is
};

struct SemanticSlamResults {
  std::vector<Pose3> poses;  ///< T_world_robot per keyframe
  std::vector<LandmarkEstimate> landmarks;
  /// Per keyframe, per detection: the most likely landmark, or -1 when the new/clutter
  /// column is (a detection inside some gate that started no landmark: clutter).
  std::vector<std::vector<int>> most_likely;
  /// Per keyframe, per detection: the landmark of the largest weight, the new/clutter column
  /// left out (-1 when no landmark has a weight above 0), and that weight.
  std::vector<std::vector<int>> best_landmark;
  std::vector<std::vector<double>> best_landmark_weight;
  int em_iterations = 0;        ///< E-M rounds of the last Solve
  bool converged = false;       ///< the last Solve met the tolerances before max_em_iterations
  int e_steps = 0;              ///< keyframe E steps computed so far
  int approximate_e_steps = 0;  ///< of which at least one block used the approximation
  double cost = 0.0;            ///< the M step's final objective (Eq. 7, negative log)
};

/// One robot's semantic map. Keyframes come in order: the first fixes the world frame at
/// `T_world_first`; each later one carries odometry from the previous keyframe.
class SemanticSlam {
 public:
  /// Throws ConfigError for invalid params, camera or detector model.
  SemanticSlam(const CameraInfo& camera, DetectorModel model, SemanticSlamParams params = {},
               const Pose3& T_world_first = Pose3());

  /// Adds a keyframe with odometry T_prev_this (ignored for the first) and its information
  /// (6x6, (translation, rotation) order, of the error Log(T_prev_this^-1 T_prev^-1 T_this)).
  /// Associates its detections against the current estimate: "em" computes their E step and
  /// starts landmarks for detections outside every gate (or mostly new); "hard" assigns each
  /// to one landmark or a new one (SolveAssignment on -log likelihoods). Returns the
  /// keyframe's index. Throws ValueError for a bad detection (CheckDetection), non-finite
  /// odometry or an information matrix that is not symmetric positive semi-definite.
  size_t AddKeyframe(const Pose3& T_prev_this, const Matrix6& information,
                     const std::vector<Detection>& detections);

  /// Runs EM (or, for "hard", the M step on the fixed associations) until converged or
  /// max_em_iterations: E step on the last `window` keyframes (0: all), M step on every
  /// pose and landmark (Levenberg-Marquardt, CHOLMOD), class posteriors updated.
  SemanticSlamResults Solve(size_t window = 0);

  /// The current estimate and associations (what Solve returns, without solving).
  SemanticSlamResults Results() const;
  size_t num_keyframes() const { return keyframes_.size(); }
  size_t num_landmarks() const { return landmarks_.size(); }
  const SemanticSlamParams& params() const { return params_; }

 private:
  struct Keyframe {
    Pose3 T_world_robot;
    Pose3 T_prev_this;
    Matrix6 information = Matrix6::Zero();
    /// Covariance of the pose (right perturbation) relative to the last M step's map: the
    /// odometry since then, propagated; zero after an M step.
    Matrix6 pose_covariance = Matrix6::Zero();
    std::vector<Detection> detections;
    std::vector<Eigen::Matrix2d> covariance;  // per detection
    std::vector<int> visible;                 // landmark indices, the columns of `w`
    Eigen::MatrixXd w;                        // detections x (visible + 1)
  };
  struct Landmark {
    Eigen::Vector3d position;
    Eigen::Vector3d prior;
    bool planar = false;
    Eigen::VectorXd class_log_posterior;
    double support = 0.0;       // sum of the weights of the detections on it
    double gate_support = 0.0;  // the largest support so far: the gate only narrows
  };

  void EStep(size_t keyframe);
  void AssociateHard(size_t keyframe);
  int StartLandmark(size_t keyframe, size_t detection);
  void PairLikelihoods(size_t keyframe, Eigen::MatrixXd* a, Eigen::VectorXd* c) const;
  std::vector<int> VisibleLandmarks(const Keyframe& kf) const;
  void UpdateClassPosteriors();
  /// Merges landmarks closer than merge_distance_m with the same most likely class.
  void MergeLandmarks();
  double MStep();
  /// The M step's objective at (poses, points); with `h` and `g`, also the Gauss-Newton
  /// normal equations' triplets and gradient.
  double Evaluate(const std::vector<Pose3>& poses, const std::vector<Eigen::Vector3d>& points,
                  std::vector<Eigen::Triplet<double>>* h, Eigen::VectorXd* g) const;

  CameraInfo camera_;
  DetectorModel model_;
  SemanticSlamParams params_;
  Pose3 T_world_first_;
  std::vector<Keyframe> keyframes_;
  std::vector<Landmark> landmarks_;
  int e_steps_ = 0;
  int approximate_e_steps_ = 0;
  int last_iterations_ = 0;
  bool last_converged_ = false;
  double last_cost_ = 0.0;
};

}  // namespace rendezvous::association

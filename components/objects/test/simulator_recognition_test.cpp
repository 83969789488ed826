// Known-model pose estimation on simulator keyframes: true detections are found within a few
// cm and degrees; false positives and wrong classes are rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "sim_helpers.h"

namespace rendezvous::objects {
namespace {

using simulator::Detection;
using simulator::ObjectWorld;

const ObjectWorld& World() {
  static const ObjectWorld world = [] {
    simulator::ObjectWorldParams p;
    p.num_robots = 2;
    p.objects_per_class = 2;
    p.hub_visits = 1;
    return simulator::MakeObjectWorld(p);
  }();
  return world;
}

struct Outcome {
  bool true_detection = false;
  bool accepted = false;
  double t_err = 0, r_err = 0;
  std::string reason;
};

// Segments and aligns detections of every `stride`-th keyframe; `wrong_class` aligns the model
// of another class instead of the detected one.
std::vector<Outcome> RunDetections(const ObjectWorld& w, size_t stride, size_t max_true,
                                   bool wrong_class, const ModelAlignmentParams& params) {
  std::vector<Outcome> out;
  size_t n_true = 0;
  for (const simulator::RobotRun& run : w.robots) {
    for (size_t k = 0; k < run.keyframes.size(); k += stride) {
      const simulator::Keyframe& kf = run.keyframes[k];
      for (const Detection& d : kf.detections) {
        if (d.object_id >= 0 && n_true >= max_true) continue;
        const Segment seg = SegmentDetection(kf.points, d.box, w.camera,
                                             testing::SimSegmentParams(w.camera.T_robot_camera));
        Outcome o;
        o.true_detection = d.object_id >= 0;
        n_true += o.true_detection;
        if (seg.termination != SegmentationTermination::kSegmented) {
          o.reason = "segment: " + seg.message;
          out.push_back(o);
          continue;
        }
        const uint32_t cls = wrong_class ? (d.class_id + 2) % w.classes.size() : d.class_id;
        const ModelAlignmentSummary a =
            AlignModel(w.classes[cls].model_points, testing::Select(kf.points, seg.indices), params,
                       params.method == ModelAlignmentMethod::kUpright
                           ? testing::UprightFloorGuess(w.camera, seg.centroid_camera)
                           : testing::UprightGuess(w.camera.T_robot_camera, seg.centroid_camera));
        o.accepted = a.termination == ModelAlignmentTermination::kAligned;
        o.reason = a.message;
        if (o.true_detection) {
          const simulator::ObjectInstance& obj = w.objects[d.object_id];
          const Pose3 T_world_object =
              run.T_world_robot[k] * w.camera.T_robot_camera * a.T_scene_model;
          o.t_err = (T_world_object.t - obj.T_world_object.t).norm();
          o.r_err = testing::RotationError(T_world_object.R, obj.T_world_object.R,
                                           testing::SymmetryOf(w.classes[obj.class_id]));
        }
        if (std::getenv("OBJECTS_TEST_VERBOSE"))
          std::printf("%s cls=%s pts=%zu acc=%d t=%.3f r=%.1f fit=%.4f in=%.2f cov=%.2f %s\n",
                      o.true_detection ? "TRUE" : "FP  ", w.classes[cls].name.c_str(),
                      seg.indices.size(), o.accepted, o.t_err, o.r_err * 180 / M_PI,
                      a.fitness_rmse_m, a.inlier_ratio, a.model_coverage, a.message.c_str());
        out.push_back(o);
      }
    }
  }
  return out;
}

ModelAlignmentParams GuidedParams() {
  ModelAlignmentParams p;
  p.use_global = false;  // the guess and its yaw hypotheses suffice for upright objects
  return p;
}

TEST(SimulatorRecognition, YawSymmetryIsDetectedFromTheModelPoints) {
  // The catalogue's orders, from the parts (SymmetryOf): chair none, table / box / cabinet
  // 180 degrees, bin continuous. DetectYawSymmetry sees only the 500 sampled points.
  for (const simulator::ObjectClass& c : World().classes) {
    const testing::YawSymmetry sym = testing::SymmetryOf(c);
    const int expected = sym.continuous ? 0 : static_cast<int>(sym.yaws.size());
    EXPECT_EQ(DetectYawSymmetry(c.model_points), expected) << c.name;
  }
}

TEST(SimulatorRecognition, TrueDetectionsAreFoundWithinFewCentimetres) {
  const std::vector<Outcome> r = RunDetections(World(), 3, 80, false, GuidedParams());
  int n = 0, accepted = 0, good = 0;
  for (const Outcome& o : r) {
    if (!o.true_detection) continue;
    ++n;
    if (!o.accepted) continue;
    ++accepted;
    good += o.t_err < 0.05 && o.r_err < 5.0 * M_PI / 180;
  }
  ASSERT_GE(n, 40);
  EXPECT_GE(accepted, 0.6 * n) << accepted << " of " << n << " accepted";
  // Most accepted estimates are right. Known gap: sparse (64x48) views of a chair seen
  // diagonally, or of one face of a box, also fit a 90-degree yaw (measured: 40 of 56 good).
  EXPECT_GE(good, 0.65 * accepted)
      << good << " of " << accepted << " accepted are within 5 cm, 5 deg";
}

ModelAlignmentParams UprightParams() {
  ModelAlignmentParams p = GuidedParams();
  p.method = ModelAlignmentMethod::kUpright;
  p.max_scene_points = 600;  // as the object mapper
  return p;
}

struct Counts {
  int n = 0, accepted = 0, good = 0;
};
Counts CountTrue(const std::vector<Outcome>& r) {
  Counts c;
  for (const Outcome& o : r) {
    if (!o.true_detection) continue;
    ++c.n;
    if (!o.accepted) continue;
    ++c.accepted;
    c.good += o.t_err <= 0.05 && o.r_err <= 10.0 * M_PI / 180;
  }
  return c;
}

TEST(SimulatorRecognition, UprightAlignmentIsRightMoreOftenThanTheYawSweep) {
  // The same detections through both methods; right = within 5 cm and 10 deg (up to the
  // class's symmetry).
  const Counts up = CountTrue(RunDetections(World(), 3, 80, false, UprightParams()));
  const Counts sweep = CountTrue(RunDetections(World(), 3, 80, false, GuidedParams()));
  ASSERT_GE(up.n, 40);
  std::printf("upright: %d of %d accepted, %d right; yaw sweep: %d accepted, %d right\n",
              up.accepted, up.n, up.good, sweep.accepted, sweep.good);
  EXPECT_GE(up.accepted, 0.65 * up.n) << up.accepted << " of " << up.n << " accepted";
  EXPECT_GE(up.good, 0.85 * up.accepted) << up.good << " of " << up.accepted << " right";
  EXPECT_GT(up.good, sweep.good);
}

TEST(SimulatorRecognition, UprightRejectsFalsePositivesAndWrongClasses) {
  int n_fp = 0, acc_fp = 0;
  for (const Outcome& o : RunDetections(World(), 1, 0, false, UprightParams())) {
    if (o.true_detection) continue;
    ++n_fp;
    acc_fp += o.accepted;
  }
  ASSERT_GE(n_fp, 10);
  EXPECT_LE(acc_fp, 0.1 * n_fp) << acc_fp << " of " << n_fp << " false positives accepted";
  const Counts wrong = CountTrue(RunDetections(World(), 3, 60, true, UprightParams()));
  ASSERT_GE(wrong.n, 30);
  EXPECT_LE(wrong.accepted, 0.2 * wrong.n)
      << wrong.accepted << " of " << wrong.n << " wrong-class alignments accepted";
}

TEST(SimulatorRecognition, FalsePositivesAreMostlyRejected) {
  const std::vector<Outcome> r = RunDetections(World(), 1, 0, false, GuidedParams());
  int n = 0, accepted = 0;
  for (const Outcome& o : r) {
    if (o.true_detection) continue;
    ++n;
    accepted += o.accepted;
  }
  ASSERT_GE(n, 10);
  EXPECT_LE(accepted, 0.2 * n) << accepted << " of " << n << " false positives accepted";
}

TEST(SimulatorRecognition, WrongClassModelsAreRejected) {
  const std::vector<Outcome> r = RunDetections(World(), 3, 60, true, GuidedParams());
  int n = 0, accepted = 0;
  for (const Outcome& o : r) {
    if (!o.true_detection) continue;
    ++n;
    accepted += o.accepted;
  }
  ASSERT_GE(n, 30);
  // Measured: 10 of 60 (similar footprints: box / cabinet faces, chair / table legs).
  EXPECT_LE(accepted, 0.2 * n) << accepted << " of " << n << " wrong-class alignments accepted";
}

}  // namespace
}  // namespace rendezvous::objects

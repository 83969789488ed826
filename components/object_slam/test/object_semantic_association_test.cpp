// Tests of the object mapper's em/hard association through SemanticSlam: its params, and a
// camera robot that sees two objects of one class close together and one of another.
#include "rendezvous/object_slam/object_semantic_association.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/object_slam/landmark_mapper.h"

namespace rendezvous::object_slam {
namespace {

TEST(ObjectSemanticParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(ObjectSemanticParams().IsValid(&why)) << why;
  MapperParams p;
  EXPECT_EQ(p.association, PointAssociation::kNearest);
  p.association = PointAssociation::kEm;
  EXPECT_TRUE(p.IsValid(&why)) << why;
}

TEST(ObjectSemanticParams, FromParamsReadsAndNamesBadFields) {
  const MapperParams p = MapperParams::FromParams(ParamNode::Parse(
      "association: hard\nsemantic:\n  solve_every_keyframes: 4\n  class_correct: 0.8\n"
      "  extent_model: false\n  slam:\n    landmark_sigma_m: 0.5\n"));
  EXPECT_EQ(p.association, PointAssociation::kHard);
  EXPECT_EQ(p.semantic.solve_every_keyframes, 4);
  EXPECT_EQ(p.semantic.class_correct, 0.8);
  EXPECT_FALSE(p.semantic.extent_model);
  EXPECT_EQ(p.semantic.slam.landmark_sigma_m, 0.5);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"association: soft\n", "association"},
      {"semantic:\n  solve_every_keyframes: 0\n", "solve_every_keyframes"},
      {"semantic:\n  solve_window_keyframes: -1\n", "solve_window_keyframes"},
      {"semantic:\n  class_correct: 0\n", "class_correct"},
      {"semantic:\n  depth_sigma_fraction: -0.1\n", "depth_sigma_fraction"},
      {"semantic:\n  clutter_landmark_weight: -0.5\n", "clutter_landmark_weight"},
      {"semantic:\n  slam:\n    method: em\n", "method"},
      {"semantic:\n  slam:\n    landmark_sigma_m: -1\n", "landmark_sigma_m"},
      {"semantic:\n  windw: 3\n", "windw"},
  };
  for (const auto& [yaml, field] : bad) {
    try {
      MapperParams::FromParams(ParamNode::Parse(yaml));
      FAIL() << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

// A forward-looking camera on a robot (camera z along the robot's x, image x to its right).
CameraInfo SemanticForwardCamera() {
  CameraInfo c = CameraInfo::Pinhole(640, 480, 500, 500, 320, 240);
  Matrix3 R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // columns: the camera's axes in the robot frame
  c.T_robot_camera = Pose3(R, Eigen::Vector3d(0, 0, 0.5));
  return c;
}

struct SemanticTrueObject {
  uint32_t class_id;
  Eigen::Vector3d t_world;
};

std::vector<ObjectClassInfo> SemanticTestClasses() {
  return {{"bin", Eigen::Vector3d(0.4, 0.4, 0.6), YawSymmetry{0}},
          {"table", Eigen::Vector3d(1.0, 0.6, 0.7), YawSymmetry{2}}};
}

// Two bins 0.9 m apart and a table; the robot drives along x towards them. Each visible object
// gives a box (its centre's projection, its size over the depth), the depth of its near side,
// and a model-aligned measurement at its true pose in the robot frame (a clean aligner). The
// true object of each measurement's landmark is returned per landmark index.
struct SemanticDriveResult {
  std::map<uint64_t, std::set<int>> objects_of_landmark;
  size_t measurements = 0, unassociated = 0;
  std::vector<int64_t> landmark_mid_mission;  // per detection record, after keyframe 11
};

SemanticDriveResult SemanticDrive(LandmarkMapper* m) {
  const CameraInfo camera = SemanticForwardCamera();
  const std::vector<SemanticTrueObject> objects = {
      {0, {6.0, 0.45, 0.3}}, {0, {6.0, -0.45, 0.3}}, {1, {7.0, 2.0, 0.35}}};
  const auto classes = SemanticTestClasses();
  m->SetCamera(camera);
  const Pose3 step(Matrix3::Identity(), Eigen::Vector3d(0.25, 0, 0));
  std::map<std::pair<uint64_t, size_t>, int> truth;  // (keyframe, slot) -> object
  SemanticDriveResult r;
  for (uint64_t k = 0; k < 14; ++k) {
    if (k == 12) {
      for (const DetectionAssociation& d : m->detections())
        r.landmark_mid_mission.push_back(d.landmark);
    }
    m->AddKeyframe(k, k == 0 ? Pose3() : step, Matrix6::Identity() * 1e4);
    const Pose3 T_world_robot(Matrix3::Identity(), Eigen::Vector3d(0.25 * k, 0, 0));
    const Pose3 T_world_camera = T_world_robot * camera.T_robot_camera;
    for (size_t i = 0; i < objects.size(); ++i) {
      const Eigen::Vector3d p = T_world_camera.Inverse() * objects[i].t_world;
      if (p.z() < 0.5) continue;
      const Eigen::Vector2d uv = camera.Project(p);
      const Eigen::Vector3d& e = classes[objects[i].class_id].extent;
      const double w = 500 * e.x() / p.z(), h = 500 * e.z() / p.z();
      BoxDetection d;
      d.class_id = objects[i].class_id;
      d.score = 0.9;
      d.box = {uv.x() - w / 2, uv.y() - h / 2, uv.x() + w / 2, uv.y() + h / 2};
      if (d.box.u_min < 0 || d.box.v_min < 0 || d.box.u_max > 640 || d.box.v_max > 480) continue;
      d.surface_depth_m = p.z() - 0.5 * e.x();
      const size_t slot = m->AddDetection(k, d);
      ObjectObservation o;
      o.keyframe = k;
      o.class_id = d.class_id;
      o.T_robot_object = T_world_robot.Inverse() * Pose3(Matrix3::Identity(), objects[i].t_world);
      o.information = Matrix6::Identity() * 400.0;
      o.detection = slot;
      m->AddObservation(o);
      truth[{k, slot}] = static_cast<int>(i);
    }
  }
  m->Finish();
  for (const DetectionAssociation& d : m->detections()) {
    EXPECT_TRUE(d.measured);
    ++r.measurements;
    if (d.landmark < 0) {
      ++r.unassociated;
      continue;
    }
    r.objects_of_landmark[static_cast<uint64_t>(d.landmark)].insert(truth.at({d.keyframe, d.slot}));
  }
  return r;
}

class ObjectSemanticMapper : public ::testing::TestWithParam<PointAssociation> {};

TEST_P(ObjectSemanticMapper, SeparatesTwoCloseObjectsOfOneClass) {
  MapperParams p;
  p.association = GetParam();
  p.semantic.solve_every_keyframes = 5;
  LandmarkMapper m(0, SemanticTestClasses(), p);
  const SemanticDriveResult r = SemanticDrive(&m);
  ASSERT_GT(r.measurements, 20u);
  EXPECT_LE(r.unassociated, 2u);
  // One landmark per object, each measured from one object only.
  std::set<int> seen;
  for (const auto& [l, objects] : r.objects_of_landmark) {
    EXPECT_EQ(objects.size(), 1u) << "landmark " << l;
    seen.insert(objects.begin(), objects.end());
  }
  EXPECT_EQ(seen.size(), 3u);
  EXPECT_EQ(m.ConfirmedLandmarks().size(), 3u);
  // The graph carries the factors of the associated measurements to confirmed landmarks.
  const PoseGraph g = m.Graph();
  EXPECT_EQ(g.NumVariables(), m.num_keyframes() + 3);
  EXPECT_EQ(g.NumFactors(), m.num_keyframes() - 1 + r.measurements - r.unassociated);
  ASSERT_NE(m.semantic(), nullptr);
  if (GetParam() == PointAssociation::kEm) {
    EXPECT_GT(m.semantic()->results().e_steps, 0);
  }
  // Landmark indices survive later solves (object lists and constraints keep naming them).
  size_t kept = 0;
  for (size_t i = 0; i < r.landmark_mid_mission.size(); ++i) {
    if (r.landmark_mid_mission[i] < 0) continue;
    EXPECT_EQ(m.detections()[i].landmark, r.landmark_mid_mission[i]) << "detection " << i;
    ++kept;
  }
  EXPECT_GT(kept, 10u);
}

INSTANTIATE_TEST_SUITE_P(EmAndHard, ObjectSemanticMapper,
                         ::testing::Values(PointAssociation::kEm, PointAssociation::kHard),
                         [](const auto& info) { return ToString(info.param); });

TEST(ObjectSemanticMapper, NearestRecordsTheLandmarkOfEachMeasuredDetection) {
  LandmarkMapper m(0, SemanticTestClasses());
  m.SetCamera(SemanticForwardCamera());  // no-op for nearest
  EXPECT_EQ(m.semantic(), nullptr);
  m.AddKeyframe(0, Pose3(), Matrix6::Zero());
  BoxDetection d;
  d.box = {100, 100, 200, 220};
  EXPECT_EQ(m.AddDetection(0, d), 0u);
  EXPECT_EQ(m.AddDetection(0, d), 1u);
  ObjectObservation o;
  o.T_robot_object = Pose3(Matrix3::Identity(), Eigen::Vector3d(3, 0, 0.3));
  o.detection = 1;
  const uint64_t l = m.AddObservation(o);
  ASSERT_EQ(m.detections().size(), 2u);
  EXPECT_EQ(m.detections()[0].landmark, -1);
  EXPECT_FALSE(m.detections()[0].measured);
  EXPECT_EQ(m.detections()[1].landmark, static_cast<int64_t>(l));
  EXPECT_TRUE(m.detections()[1].measured);
  o.detection = 5;
  EXPECT_THROW(m.AddObservation(o), ValueError);
  EXPECT_THROW(m.AddDetection(3, d), ValueError);
}

TEST(ObjectSemanticMapper, RejectsMissingCameraDetectionAndBadBoxes) {
  MapperParams p;
  p.association = PointAssociation::kEm;
  {
    LandmarkMapper m(0, SemanticTestClasses(), p);
    EXPECT_THROW(m.AddKeyframe(0, Pose3(), Matrix6::Zero()), ConfigError);
  }
  LandmarkMapper m(0, SemanticTestClasses(), p);
  m.SetCamera(SemanticForwardCamera());
  m.AddKeyframe(0, Pose3(), Matrix6::Zero());
  ObjectObservation o;
  o.T_robot_object = Pose3(Matrix3::Identity(), Eigen::Vector3d(3, 0, 0.3));
  EXPECT_THROW(m.AddObservation(o), ValueError);  // em needs the detection it came from
  BoxDetection empty;
  empty.box = {100, 100, 100, 200};
  EXPECT_THROW(m.AddDetection(0, empty), ValueError);
  BoxDetection unknown;
  unknown.class_id = 7;
  unknown.box = {100, 100, 150, 200};
  EXPECT_THROW(m.AddDetection(0, unknown), ValueError);
  EXPECT_THROW(ObjectSemanticAssociation(PointAssociation::kNearest, {}, SemanticForwardCamera(),
                                         {Eigen::Vector3d::Ones()}),
               ConfigError);
}

}  // namespace
}  // namespace rendezvous::object_slam

// RobotMap: poses at the latest estimate (team, carried by odometry, or odometry alone), objects
// joined across robots by constraints, the OctoMap read back with OctoMap's own reader, bad input.
#include "rendezvous/map_export/robot_map.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <limits>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous::map_export {
namespace {

class RobotMapTest : public TempDirTest {};

const std::vector<std::string> kClasses = {"chair", "table"};

Pose3 At(double x, double y, double yaw = 0.0) { return Pose3::FromPlanar(x, y, yaw); }

// Robot `robot`'s graph: keyframes 0..n-1 one metre apart along x (odometry frame).
PoseGraph Line(uint32_t robot, int n) {
  PoseGraph g;
  for (int k = 0; k < n; ++k) g.AddVariable(Key::Pose(robot, k), At(k, 0));
  return g;
}

ObjectEstimate Object(uint32_t robot, uint64_t index, const Pose3& T, uint32_t cls = 0) {
  ObjectEstimate o;
  o.id = Key::Object(robot, index);
  o.class_id = cls;
  o.T_odom_object = T;
  o.extent_m = Eigen::Vector3d(0.5, 0.5, 0.9);
  o.covariance = Matrix6::Identity() * 0.01;
  return o;
}

// A camera looking along the robot's x axis (optical frame: z forward, x right, y down).
Pose3 ForwardCamera() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return Pose3(R, Eigen::Vector3d(0, 0, 0.5));
}

// A wall `d` metres ahead of the camera, 2 m x 2 m, every 2 cm.
std::vector<Eigen::Vector3f> Wall(float d) {
  std::vector<Eigen::Vector3f> pts;
  for (float x = -1; x <= 1; x += 0.02f) {
    for (float y = -1; y <= 0.4f; y += 0.02f) pts.emplace_back(x, y, d);
  }
  return pts;
}

TEST(RobotMapParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(RobotMapParams().IsValid(&why)) << why;
}

TEST(RobotMapParams, BadValueNamesTheField) {
  const ParamNode n =
      ParamNode::Parse("map_export:\n  resolution_m: -1\n", "p.yaml").Section("map_export");
  try {
    RobotMapParams::FromParams(n);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("map_export.resolution_m"), std::string::npos) << e.what();
  }
}

TEST_F(RobotMapTest, WithoutTeamEstimateTheMapIsInTheOdometryFrame) {
  RobotMap map(1, kClasses);
  map.SetLocalGraph(Line(1, 3));
  const auto poses = map.KeyframePoses();
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_NEAR(poses.at(2).t.x(), 2.0, 1e-12);
  EXPECT_FALSE(map.Frame().team);
  EXPECT_EQ(map.Frame().anchor, 1u);
}

TEST_F(RobotMapTest, NewerKeyframesAreCarriedByOdometryFromTheLastTeamEstimatedOne) {
  RobotMap map(1, kClasses);
  map.SetLocalGraph(Line(1, 5));
  TeamEstimate e;
  e.run = 7;
  e.team = {0, 1};
  // The team frame is robot 0's: robot 1's keyframes 0..2 sit 10 m further along y, turned 90 deg.
  for (int k = 0; k < 3; ++k) e.T_team_variable[Key::Pose(1, k)] = At(0, 10, M_PI / 2) * At(k, 0);
  map.SetTeamEstimate(e);
  const auto poses = map.KeyframePoses();
  EXPECT_NEAR((poses.at(2).t - Eigen::Vector3d(0, 12, 0)).norm(), 0.0, 1e-9);
  // Keyframes 3 and 4 were not in the run: one and two metres on from keyframe 2, in its heading.
  EXPECT_NEAR((poses.at(4).t - Eigen::Vector3d(0, 14, 0)).norm(), 0.0, 1e-9);
  EXPECT_TRUE(map.Frame().team);
  EXPECT_EQ(map.Frame().anchor, 0u);
  EXPECT_EQ(map.Stats().keyframes_team, 3u);
}

TEST_F(RobotMapTest, TeamEstimateWithAnotherRobotsVariableIsRejected) {
  RobotMap map(1, kClasses);
  TeamEstimate e;
  e.run = 3;
  e.team = {0, 1};
  e.T_team_variable[Key::Pose(0, 4)] = Pose3();
  try {
    map.SetTeamEstimate(e);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("run 3: variable a4 is not robot 1's"), std::string::npos)
        << e.what();
  }
  e.T_team_variable.clear();
  e.team = {0, 2};
  EXPECT_THROW(map.SetTeamEstimate(e), Error);
  EXPECT_FALSE(map.Frame().team);
}

TEST_F(RobotMapTest, NonFiniteCloudIsRejectedNamingKeyframeAndPoint) {
  RobotMap map(0, kClasses);
  std::vector<Eigen::Vector3f> pts = Wall(2.0f);
  pts[5].y() = std::numeric_limits<float>::quiet_NaN();
  try {
    map.AddCloud(4, 1.0, pts);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cloud of keyframe 4: point 5 is not finite"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(map.Stats().clouds, 0u);
  map.AddCloud(4, 1.0, Wall(2.0f));
  EXPECT_THROW(map.AddCloud(4, 1.0, Wall(2.0f)), Error);  // duplicate
}

TEST_F(RobotMapTest, CloudsAreKeptVoxelFiltered) {
  RobotMapParams p;
  p.resolution_m = 0.1;
  RobotMap map(0, kClasses, p);
  const auto wall = Wall(2.0f);
  map.AddCloud(0, 0.0, wall);
  // 2 m x 1.4 m at 0.1 m: about 20 x 15 voxels, from 101 x 71 points.
  EXPECT_LT(map.Stats().points_stored, 400u);
  EXPECT_GT(map.Stats().points_stored, 250u);
  p.max_points_per_keyframe = 50;
  RobotMap capped(0, kClasses, p);
  capped.AddCloud(0, 0.0, wall);
  EXPECT_EQ(capped.Stats().points_stored, 50u);
}

TEST_F(RobotMapTest, UnknownClassAndForeignIdsAreRejected) {
  RobotMap map(0, kClasses);
  try {
    map.SetOwnObjects({Object(0, 0, Pose3()), Object(0, 1, Pose3(), 5)});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("own objects: objects[1].class_id: unknown class 5"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(map.SetOwnObjects({Object(2, 0, Pose3())}), Error);
  try {
    map.SetReceivedObjects(1, {Object(3, 0, Pose3())});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("received from robot 1: objects[0].id"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(map.SetReceivedObjects(0, {}), Error);
  EXPECT_TRUE(map.Objects().empty());
}

TEST_F(RobotMapTest, ReceivedObjectsAreJoinedAndPlacedByTheConstraints) {
  // Robot 1's odometry frame is robot 0's moved 5 m along x and turned 90 degrees.
  const Pose3 T_odom0_odom1 = At(5, 0, M_PI / 2);
  const Pose3 chair_world = At(1, 2), table_world = At(3, -1);
  RobotMap map(0, kClasses);
  PoseGraph g = Line(0, 2);
  g.AddVariable(Key::Object(0, 0), chair_world);
  RelativePoseFactor f;
  f.from = Key::Object(0, 0);
  f.to = Key::Object(1, 4);
  f.T_from_to = Pose3();  // the same chair
  g.EnsureVariable(f.to);
  g.AddFactor(f);
  map.SetLocalGraph(g);
  map.SetOwnObjects({Object(0, 0, chair_world)});
  map.SetReceivedObjects(1, {Object(1, 4, T_odom0_odom1.Inverse() * chair_world),
                             Object(1, 5, T_odom0_odom1.Inverse() * table_world, 1)});
  // A robot we hold no constraint with: its objects cannot be placed.
  map.SetReceivedObjects(2, {Object(2, 0, At(9, 9))});
  const auto objects = map.Objects();
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].id, Key::Object(0, 0));
  EXPECT_EQ(objects[0].class_name, "chair");
  EXPECT_EQ(objects[0].observed_by, (std::vector<uint32_t>{0, 1}));
  EXPECT_NEAR((objects[0].T_world_object.t - chair_world.t).norm(), 0.0, 1e-9);
  EXPECT_EQ(objects[1].id, Key::Object(1, 5));
  EXPECT_EQ(objects[1].class_name, "table");
  EXPECT_NEAR((objects[1].T_world_object.t - table_world.t).norm(), 0.0, 1e-9);
  EXPECT_NEAR((objects[1].T_world_object.R - table_world.R).norm(), 0.0, 1e-9);
  EXPECT_EQ(map.Stats().unplaced_objects, 1u);
}

TEST_F(RobotMapTest, ThreePairsPlaceTheirObjectsByPositionsWhateverTheirOrientations) {
  // Round bins: each robot's yaw of the same bin is arbitrary, the constraint says so.
  const Pose3 T_odom0_odom1 = At(5, 0, M_PI / 2);
  const std::vector<Pose3> bins = {At(1, 2), At(4, -1), At(2, 5)};
  const Pose3 table = At(3, 3, 0.4);
  RobotMap map(0, kClasses);
  PoseGraph g = Line(0, 2);
  std::vector<ObjectEstimate> mine, theirs;
  for (size_t i = 0; i < bins.size(); ++i) {
    const Pose3 T_mine = bins[i] * At(0, 0, 0.7 * i);  // our yaw of bin i
    const Pose3 T_theirs = T_odom0_odom1.Inverse() * bins[i] * At(0, 0, -1.1 * i + 2);  // theirs
    g.AddVariable(Key::Object(0, i), T_mine);
    mine.push_back(Object(0, i, T_mine));
    theirs.push_back(Object(1, i, T_theirs));
    RelativePoseFactor f;
    f.from = Key::Object(0, i);
    f.to = Key::Object(1, i);
    f.T_from_to =
        Pose3(At(0, 0, 1.3 * i).R, Eigen::Vector3d::Zero());  // a symmetry element, not the truth
    g.EnsureVariable(f.to);
    g.AddFactor(f);
  }
  theirs.push_back(Object(1, 9, T_odom0_odom1.Inverse() * table, 1));
  map.SetLocalGraph(g);
  map.SetOwnObjects(mine);
  map.SetReceivedObjects(1, theirs);
  const auto objects = map.Objects();
  ASSERT_EQ(objects.size(), 4u);
  EXPECT_EQ(objects[3].id, Key::Object(1, 9));
  EXPECT_NEAR((objects[3].T_world_object.t - table.t).norm(), 0.0, 1e-9);
  EXPECT_NEAR((objects[3].T_world_object.R - table.R).norm(), 0.0, 1e-9);
}

TEST_F(RobotMapTest, WritesAnOctomapAtTheCurrentEstimateReadableByOctomap) {
  RobotMapParams p;
  p.resolution_m = 0.1;
  RobotMap map(0, kClasses, p);
  map.SetCameraExtrinsics(ForwardCamera());
  map.AddCloud(0, 0.5, Wall(3.0f));  // waits for its pose
  EXPECT_EQ(map.Stats().clouds_waiting, 1u);
  map.SetLocalGraph(Line(0, 1));
  map.SetOwnObjects({Object(0, 0, At(2, 0))});
  ExportResult r = map.Write(dir_.string());
  ASSERT_EQ(r.files.size(), 4u);
  EXPECT_GT(r.octomap.occupied_leaves, 100u);
  EXPECT_EQ(r.objects, 1u);
  octomap::OcTree tree(0.05);
  ASSERT_TRUE(tree.readBinary(Path("map.bt")));
  EXPECT_NEAR(tree.getResolution(), 0.1, 1e-9);
  auto occupied = [&](double x, double y, double z) {
    const octomap::OcTreeNode* n = tree.search(x, y, z);
    return n && tree.isNodeOccupied(n);
  };
  EXPECT_TRUE(occupied(3.05, 0.0, 0.55));  // the wall, 3 m ahead of the camera
  EXPECT_FALSE(occupied(1.5, 0.0, 0.55));  // free space before it
  EXPECT_EQ(ReadObjectMapJson(Path("objects.json")).size(), 1u);

  // A team run moves the keyframe 4 m along y: the rebuilt map moves with it.
  TeamEstimate e;
  e.run = 1;
  e.team = {0, 3};
  e.T_team_variable[Key::Pose(0, 0)] = At(0, 4);
  map.SetTeamEstimate(e);
  map.Write(dir_.string());
  octomap::OcTree moved(0.05);
  ASSERT_TRUE(moved.readBinary(Path("map.bt")));
  const octomap::OcTreeNode* n = moved.search(3.05, 4.0, 0.55);
  EXPECT_TRUE(n && moved.isNodeOccupied(n));
  n = moved.search(3.05, 0.0, 0.55);
  EXPECT_FALSE(n && moved.isNodeOccupied(n));
  // The own object not in the run follows the keyframe's correction.
  const auto objs = ReadObjectMapJson(Path("objects.json"));
  ASSERT_EQ(objs.size(), 1u);
  EXPECT_NEAR((objs[0].T_world_object.t - Eigen::Vector3d(2, 4, 0)).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace rendezvous::map_export

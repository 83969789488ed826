#include "rendezvous/simulator/object_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/simulator/ground_truth_io.h"

namespace rendezvous::simulator {
namespace {

// The default world is generated once; tests that change params build their own.
const ObjectWorld& DefaultWorld() {
  static const ObjectWorld world = MakeObjectWorld(ObjectWorldParams());
  return world;
}

std::string ErrorOf(const std::string& yaml) {
  try {
    ObjectWorldParams::FromParams(ParamNode::Parse(yaml, "sim.yaml").Section("simulator"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Calls f(point in the world frame, label) for every cloud point of every robot.
template <typename F>
void ForEachWorldPoint(const ObjectWorld& w, F f) {
  for (const RobotRun& run : w.robots) {
    for (size_t k = 0; k < run.keyframes.size(); ++k) {
      const Pose3 T_world_camera = run.T_world_robot[k] * w.camera.T_robot_camera;
      const Keyframe& kf = run.keyframes[k];
      for (size_t i = 0; i < kf.points.size(); ++i) {
        f(T_world_camera * kf.points[i].cast<double>(), kf.labels[i]);
      }
    }
  }
}

TEST(ObjectWorldParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(ObjectWorldParams().IsValid(&why)) << why;
}

TEST(ObjectWorldParams, FromParamsReadsSectionsAndClasses) {
  const ParamNode n = ParamNode::Parse(
      "simulator:\n"
      "  seed: 7\n"
      "  num_robots: 2\n"
      "  camera: {width: 32, height: 24}\n"
      "  detector: {miss_probability: 0.25}\n"
      "  classes:\n"
      "    - {name: chair}\n"
      "    - {name: crate, shape: box, size_x: 0.5, size_y: 0.4, size_z: 0.3}\n"
      "    - {name: drum, shape: cylinder, size_x: 0.6, size_z: 0.9}\n");
  const ObjectWorldParams p = ObjectWorldParams::FromParams(n.Section("simulator"));
  EXPECT_EQ(p.seed, 7u);
  EXPECT_EQ(p.num_robots, 2);
  EXPECT_EQ(p.camera.width, 32);
  EXPECT_EQ(p.camera.height, 24);
  EXPECT_EQ(p.detector.miss_probability, 0.25);
  ASSERT_EQ(p.classes.size(), 3u);
  EXPECT_EQ(p.classes[0].parts.size(), 2u);  // the catalogue's chair
  EXPECT_EQ(p.classes[1].parts[0].size, Eigen::Vector3d(0.5, 0.4, 0.3));
  EXPECT_EQ(p.classes[2].parts[0].size, Eigen::Vector3d(0.6, 0.6, 0.9));
}

TEST(ObjectWorldParams, BadFieldIsNamed) {
  const std::map<std::string, std::string> cases = {
      {"simulator:\n  num_robots: 0\n", "sim.yaml:2: simulator.num_robots"},
      {"simulator:\n  camera:\n    hfov_rad: 4\n", "sim.yaml:3: simulator.camera.hfov_rad"},
      {"simulator:\n  detector: {miss_probability: 1.5}\n", "simulator.detector.miss_probability"},
      {"simulator:\n  speed_mps: 1\n", "simulator.speed_mps: unknown key"},
      {"simulator:\n  camera: {fps: 30}\n", "simulator.camera.fps: unknown key"},
      {"simulator:\n  seed: abc\n", "simulator.seed"},
      {"simulator:\n  classes: [{name: sofa}]\n", "simulator.classes[0].name: 'sofa'"},
      {"simulator:\n  classes: [{name: c, shape: cone, size_x: 1, size_y: 1, size_z: 1}]\n",
       "simulator.classes[0].shape"},
      {"simulator:\n  classes: [{name: c, shape: box, size_x: 1, size_y: -1, size_z: 1}]\n",
       "sim.yaml:2: simulator.classes[0].size_y: must be > 0"},
      {"simulator:\n  classes: [{name: chair}, {name: chair}]\n", "simulator.classes[1].name"},
      {"simulator:\n  room_x_m: 6\n", "simulator.room_x_m"},
  };
  for (const auto& [yaml, expected] : cases) {
    const std::string what = ErrorOf(yaml);
    EXPECT_NE(what.find(expected), std::string::npos) << yaml << " -> '" << what << "'";
  }
}

TEST(ObjectWorld, InvalidParamsThrowNamingTheField) {
  ObjectWorldParams p;
  p.camera.max_range_m = 0.1;
  try {
    MakeObjectWorld(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "object_world.camera.max_range_m");
  }
  p = ObjectWorldParams();
  p.objects_per_class = 200;  // cannot fit beside the paths
  try {
    MakeObjectWorld(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "object_world.objects_per_class");
  }
}

TEST(ObjectWorld, DefaultWorldHasEveryRobotObjectAndKeyframe) {
  const ObjectWorld& w = DefaultWorld();
  ASSERT_EQ(w.robots.size(), 4u);
  EXPECT_EQ(w.objects.size(), w.classes.size() * 3);
  for (const RobotRun& run : w.robots) {
    EXPECT_GT(run.keyframes.size(), 100u);
    EXPECT_EQ(run.keyframes.size(), run.T_world_robot.size());
    for (size_t k = 0; k < run.keyframes.size(); ++k) {
      const Keyframe& kf = run.keyframes[k];
      EXPECT_EQ(kf.points.size(), kf.labels.size());
      EXPECT_GT(kf.points.size(), 500u);
      EXPECT_DOUBLE_EQ(kf.stamp_s, k * w.params.keyframe_period_s);
    }
  }
}

TEST(ObjectWorld, KeyframesRespectSpacingAndTurn) {
  const ObjectWorld& w = DefaultWorld();
  for (const RobotRun& run : w.robots) {
    for (size_t k = 1; k < run.T_world_robot.size(); ++k) {
      const Pose3 rel = run.T_world_robot[k - 1].Inverse() * run.T_world_robot[k];
      EXPECT_LE(rel.t.norm(), w.params.keyframe_spacing_m + 1e-9);
      EXPECT_LE(so3::Log(rel.R).norm(), w.params.keyframe_turn_rad + 1e-9);
      EXPECT_GT(rel.t.norm() + so3::Log(rel.R).norm(), 1e-6) << "robot stood still";
    }
  }
}

TEST(ObjectWorld, IsDeterministicInTheSeed) {
  ObjectWorldParams p;
  p.num_robots = 2;
  const ObjectWorld a = MakeObjectWorld(p), b = MakeObjectWorld(p);
  ASSERT_EQ(a.robots[1].keyframes.size(), b.robots[1].keyframes.size());
  for (size_t k = 0; k < a.robots[1].keyframes.size(); ++k) {
    const Keyframe &x = a.robots[1].keyframes[k], &y = b.robots[1].keyframes[k];
    ASSERT_EQ(x.points, y.points);
    ASSERT_EQ(x.labels, y.labels);
    ASSERT_EQ(x.detections.size(), y.detections.size());
    ASSERT_EQ(x.T_prev_this.t, y.T_prev_this.t);
  }
  p.seed = 2;
  const ObjectWorld c = MakeObjectWorld(p);
  EXPECT_NE(a.objects[0].T_world_object.t, c.objects[0].T_world_object.t);
  EXPECT_NE(a.robots[0].keyframes[5].points, c.robots[0].keyframes[5].points);
  EXPECT_NE(a.robots[0].keyframes[5].T_prev_this.t, c.robots[0].keyframes[5].T_prev_this.t);
}

TEST(ObjectWorld, LabelledPointsLieOnTheirObject) {
  const ObjectWorld& w = DefaultWorld();
  // Range noise moves points along their rays: allow five sigma.
  const double tol = 5 * w.params.camera.range_sigma_m;
  std::vector<int> hits(w.objects.size(), 0);
  int room = 0, bad_room = 0, bad_object = 0;
  ForEachWorldPoint(w, [&](const Eigen::Vector3d& p, uint16_t label) {
    if (label == 0) {
      ++room;
      const bool floor = std::abs(p.z()) < tol;
      const bool wall =
          std::min({std::abs(p.x()), std::abs(p.y()), std::abs(p.x() - w.params.room_x_m),
                    std::abs(p.y() - w.params.room_y_m)}) < tol;
      bad_room += !(floor || wall);
      return;
    }
    const ObjectInstance& o = w.objects[label - 1];
    const Eigen::Vector3d q = o.T_world_object.Inverse() * p;
    bad_object += ((q.cwiseAbs() - 0.5 * o.extent).maxCoeff() > tol);
    ++hits[label - 1];
  });
  EXPECT_GT(room, 0);
  EXPECT_EQ(bad_room, 0);
  EXPECT_EQ(bad_object, 0);
  int seen = 0;
  for (int h : hits) seen += h > 0;
  EXPECT_GE(seen, static_cast<int>(w.objects.size()) * 3 / 4) << "most objects are seen";
}

TEST(ObjectWorld, CamerasStayOutsideObjects) {
  const ObjectWorld& w = DefaultWorld();
  for (const RobotRun& run : w.robots) {
    for (const Pose3& T : run.T_world_robot) {
      for (const ObjectInstance& o : w.objects) {
        const double r = 0.5 * std::hypot(o.extent.x(), o.extent.y());
        EXPECT_GE((T.t - o.T_world_object.t).head<2>().norm(),
                  r + w.params.object_clearance_m - 1e-9);
      }
    }
  }
}

TEST(Detector, MissRateMatchesConfigured) {
  ObjectWorldParams p;
  p.detector.miss_probability = 0.3;
  p.detector.false_positive_rate = 0.0;
  p.objects_per_class = 6;  // about 1200 sightings: the tolerance below is three sigma
  const ObjectWorld w = MakeObjectWorld(p);
  int visible = 0, detected = 0;
  for (const RobotRun& run : w.robots) {
    for (const Keyframe& kf : run.keyframes) {
      std::map<uint16_t, int> count;
      for (uint16_t l : kf.labels) {
        if (l > 0) ++count[l];
      }
      for (const auto& [l, c] : count) visible += c >= p.detector.min_points;
      for (const Detection& d : kf.detections) {
        ASSERT_GE(d.object_id, 0);
        ASSERT_GE(count[static_cast<uint16_t>(d.object_id + 1)], p.detector.min_points);
        ++detected;
      }
    }
  }
  ASSERT_GT(visible, 1000);
  EXPECT_NEAR(1.0 - static_cast<double>(detected) / visible, 0.3, 0.04) << visible;
}

TEST(Detector, TruePositivesDescribeTheirObject) {
  const ObjectWorld& w = DefaultWorld();
  int checked = 0;
  for (const RobotRun& run : w.robots) {
    for (size_t k = 0; k < run.keyframes.size(); ++k) {
      const Pose3 T_camera_world = (run.T_world_robot[k] * w.camera.T_robot_camera).Inverse();
      for (const Detection& d : run.keyframes[k].detections) {
        if (d.object_id < 0) continue;
        const ObjectInstance& o = w.objects[d.object_id];
        EXPECT_EQ(d.class_id, o.class_id);
        EXPECT_GE(d.score, 0.6);
        EXPECT_LE(d.score, 1.0);
        // The visible points' centroid lies within the object's box, seen from the camera.
        const Eigen::Vector3d c =
            o.T_world_object.Inverse() * (T_camera_world.Inverse() * d.centroid_camera);
        EXPECT_LE((c.cwiseAbs() - 0.5 * o.extent).maxCoeff(), 0.05);
        const Eigen::Vector2d px = w.camera.Project(d.centroid_camera);
        EXPECT_TRUE(px.x() >= d.box.u_min - 1 && px.x() <= d.box.u_max + 1 &&
                    px.y() >= d.box.v_min - 1 && px.y() <= d.box.v_max + 1);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(Detector, FalsePositivesAppearOnlyWhenEnabled) {
  ObjectWorldParams p;
  p.detector.false_positive_rate = 0.0;
  const ObjectWorld none = MakeObjectWorld(p);
  for (const RobotRun& run : none.robots) {
    for (const Keyframe& kf : run.keyframes) {
      for (const Detection& d : kf.detections) EXPECT_GE(d.object_id, 0);
    }
  }
  p.detector.false_positive_rate = 0.5;
  const ObjectWorld some = MakeObjectWorld(p);
  int keyframes = 0, spurious = 0;
  std::set<uint32_t> classes;
  for (const RobotRun& run : some.robots) {
    for (const Keyframe& kf : run.keyframes) {
      ++keyframes;
      for (const Detection& d : kf.detections) {
        if (d.object_id >= 0) continue;
        ++spurious;
        classes.insert(d.class_id);
        EXPECT_LT(d.score, 0.7 + 1e-12);
        EXPECT_GT(d.centroid_camera.z(), 0.0);
      }
    }
  }
  EXPECT_NEAR(static_cast<double>(spurious) / keyframes, 0.5, 0.06);
  EXPECT_EQ(classes.size(), some.classes.size()) << "false positives draw random classes";
  // The false positives come from their own random stream: the true detections are unchanged.
  for (size_t k = 0; k < some.robots[0].keyframes.size(); ++k) {
    int a = 0, b = 0;
    for (const Detection& d : none.robots[0].keyframes[k].detections) a += d.object_id >= 0;
    for (const Detection& d : some.robots[0].keyframes[k].detections) b += d.object_id >= 0;
    ASSERT_EQ(a, b);
  }
}

TEST(Detector, SomeObjectIsDetectedByTwoRobots) {
  const ObjectWorld& w = DefaultWorld();
  std::map<int64_t, std::set<uint32_t>> seen_by;
  for (const RobotRun& run : w.robots) {
    for (const Keyframe& kf : run.keyframes) {
      for (const Detection& d : kf.detections) {
        if (d.object_id >= 0) seen_by[d.object_id].insert(run.robot_id);
      }
    }
  }
  int shared = 0;
  for (const auto& [id, robots] : seen_by) shared += robots.size() >= 2;
  EXPECT_GE(shared, 1);
}

TEST(Rendezvous, RobotsMeetRarelyButAtLeastOnce) {
  const ObjectWorld& w = DefaultWorld();
  ASSERT_FALSE(w.rendezvous.empty());
  double duration = 0;
  for (const RobotRun& run : w.robots) {
    duration = std::max(duration, run.keyframes.size() * w.params.keyframe_period_s);
  }
  // Per robot, the seconds in which it can talk to anyone (union of its windows).
  const double dt = w.params.keyframe_period_s;
  std::map<uint32_t, std::set<long>> talking;
  for (const RendezvousWindow& win : w.rendezvous) {
    EXPECT_LT(win.robot_a, win.robot_b);
    EXPECT_LT(win.start_s, win.end_s);
    for (double t = win.start_s; t < win.end_s - 1e-9; t += dt) {
      talking[win.robot_a].insert(std::lround(t / dt));
      talking[win.robot_b].insert(std::lround(t / dt));
    }
  }
  EXPECT_EQ(talking.size(), w.robots.size()) << "every robot meets someone";
  for (const auto& [robot, steps] : talking) {
    EXPECT_LT(steps.size() * dt / duration, 0.2) << "robot " << robot;
  }
  std::set<double> starts;
  for (const RendezvousWindow& win : w.rendezvous) starts.insert(win.start_s);
  EXPECT_GE(starts.size(), 2u) << "more than one rendezvous";
}

TEST(Rendezvous, WithoutHubVisitsTheCorridorKeepsRobotsApart) {
  ObjectWorldParams p;
  p.hub_visits = 0;
  p.objects_per_class = 0;
  const ObjectWorld w = MakeObjectWorld(p);
  EXPECT_TRUE(w.rendezvous.empty());
  EXPECT_FALSE(RendezvousSchedule(w, 100.0).empty());
}

TEST(Odometry, NoiseMatchesConfigured) {
  ObjectWorldParams p;
  p.translation_sigma_m = 0.05;
  p.rotation_sigma_rad = 0.01;
  p.objects_per_class = 0;
  p.camera.width = p.camera.height = 1;  // only the odometry matters here
  const ObjectWorld w = MakeObjectWorld(p);
  Eigen::Vector3d st = Eigen::Vector3d::Zero(), sr = Eigen::Vector3d::Zero();
  Eigen::Vector3d mt = Eigen::Vector3d::Zero();
  int n = 0;
  for (const RobotRun& run : w.robots) {
    for (size_t k = 1; k < run.keyframes.size(); ++k) {
      const Pose3 rel = run.T_world_robot[k - 1].Inverse() * run.T_world_robot[k];
      const Pose3& odo = run.keyframes[k].T_prev_this;
      const Eigen::Vector3d dt = odo.t - rel.t, dr = so3::Log(rel.R.transpose() * odo.R);
      mt += dt;
      st += dt.cwiseAbs2();
      sr += dr.cwiseAbs2();
      ++n;
      EXPECT_NEAR(run.keyframes[k].information(0, 0), 1 / (0.05 * 0.05), 1e-6);
      EXPECT_NEAR(run.keyframes[k].information(5, 5), 1 / (0.01 * 0.01), 1e-3);
    }
  }
  ASSERT_GT(n, 500);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(st[i] / n), 0.05, 0.005);
    EXPECT_NEAR(std::sqrt(sr[i] / n), 0.01, 0.001);
    EXPECT_NEAR(mt[i] / n, 0.0, 4 * 0.05 / std::sqrt(n));
  }
}

TEST(Odometry, FactorsChainTheRobotsKeys) {
  const RobotRun& run = DefaultWorld().robots[2];
  const std::vector<RelativePoseFactor> f = OdometryFactors(run);
  ASSERT_EQ(f.size(), run.keyframes.size() - 1);
  EXPECT_EQ(f[0].from, Key::Pose(2, 0));
  EXPECT_EQ(f[0].to, Key::Pose(2, 1));
  EXPECT_EQ(f.back().to, Key::Pose(2, run.keyframes.size() - 1));
  EXPECT_EQ(f[3].T_from_to.t, run.keyframes[4].T_prev_this.t);
}

TEST(GroundTruth, WritesTrajectoriesObjectsAndSchedule) {
  const ObjectWorld& w = DefaultWorld();
  const std::string dir = ::testing::TempDir() + "object_world_gt";
  std::filesystem::remove_all(dir);
  WriteGroundTruth(w, dir);
  for (const RobotRun& run : w.robots) {
    std::ifstream in(dir + "/robot" + std::to_string(run.robot_id) + "_gt.tum");
    ASSERT_TRUE(in.good());
    std::string line;
    size_t poses = 0;
    double t, x, y, z, qx, qy, qz, qw;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream s(line);
      ASSERT_TRUE(s >> t >> x >> y >> z >> qx >> qy >> qz >> qw) << line;
      EXPECT_NEAR(x, run.T_world_robot[poses].t.x(), 1e-12);
      ++poses;
    }
    EXPECT_EQ(poses, run.keyframes.size());
  }
  const Json objects = ReadJsonFile(dir + "/objects_gt.json");
  ASSERT_TRUE(objects.contains("objects"));
  const Json& items = objects["objects"];
  ASSERT_EQ(items.size(), w.objects.size());
  EXPECT_EQ(items[0]["id"], w.objects[0].id);
  EXPECT_EQ(items[0]["class"], w.classes[w.objects[0].class_id].name);
  EXPECT_EQ(items[0]["extent"].size(), 3u);
  EXPECT_EQ(items[0]["pose"]["quaternion_xyzw"].size(), 4u);
  const Json schedule = ReadJsonFile(dir + "/rendezvous_gt.json");
  EXPECT_EQ(schedule["windows"].size(), w.rendezvous.size());
}

TEST(ObjectWorld, DefaultWorldIsQuickToGenerate) {
  // CPU time, not wall time: the test machines are shared.
  const std::clock_t start = std::clock();
  const ObjectWorld w = MakeObjectWorld(ObjectWorldParams());
  const double seconds = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  size_t keyframes = 0, points = 0, detections = 0;
  for (const RobotRun& run : w.robots) {
    keyframes += run.keyframes.size();
    for (const Keyframe& kf : run.keyframes) {
      points += kf.points.size();
      detections += kf.detections.size();
    }
  }
  std::cout << "default world: " << seconds << " s CPU, " << w.robots.size() << " robots, "
            << keyframes << " keyframes, " << points / keyframes << " points/keyframe, "
            << detections << " detections, " << w.rendezvous.size() << " rendezvous windows\n";
  EXPECT_LT(seconds, 1.0);  // typically about 0.1 s
}

TEST(ObjectWorld, CameraIsTheCameraParams) {
  const ObjectWorld& w = DefaultWorld();
  const CameraParams& p = w.params.camera;
  const CameraInfo& c = w.camera;
  std::string why;
  ASSERT_TRUE(c.IsValid(&why)) << why;
  EXPECT_FALSE(c.HasDistortion());
  EXPECT_EQ(c.width, static_cast<uint32_t>(p.width));
  EXPECT_EQ(c.height, static_cast<uint32_t>(p.height));
  EXPECT_EQ(c.cx(), 0.5 * p.width);
  EXPECT_EQ(c.cy(), 0.5 * p.height);
  EXPECT_EQ(c.fx(), c.fy());  // square pixels
  // The image's left and right edges are hfov / 2 off the optical axis.
  for (double u : {0.0, static_cast<double>(p.width)}) {
    EXPECT_NEAR(std::acos(c.Ray(u, c.cy()).z()), 0.5 * p.hfov_rad, 1e-12) << u;
  }
  // Optical axis ahead and pitched down, the camera height_m above the robot's frame.
  const Eigen::Vector3d axis_robot = c.T_robot_camera.R.col(2);
  EXPECT_NEAR(axis_robot.z(), -std::sin(p.pitch_down_rad), 1e-12);
  EXPECT_GT(axis_robot.x(), 0.0);
  EXPECT_NEAR(c.T_robot_camera.t.z(), p.height_m, 1e-15);
}

}  // namespace
}  // namespace rendezvous::simulator

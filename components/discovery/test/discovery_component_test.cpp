// The object_discovery component over in-process DDS: its params, its conversions, the objects
// it publishes for a cloud of a floor with two boxes, and what it makes of hostile clouds.
#include "rendezvous/discovery/discovery_component.h"

#include <gtest/gtest.h>
#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::discovery {
namespace {

using CloudType = msg::dds_::PointCloud_PubSubType;
using DetectionType = msg::dds_::ObjectDetection_PubSubType;

constexpr uint32_t kDomain = 141;

ParamNode Section(const std::string& body) {
  return ParamNode::Parse("object_discovery:\n" + body).Section("object_discovery");
}

std::unique_ptr<dds::Participant> MakeParticipant() {
  dds::ParticipantOptions o;
  o.domain_id = kDomain;
  o.partitions = {"discovery_component_test_" + std::to_string(::getpid())};
  return std::make_unique<dds::Participant>(o);
}

struct Box {
  Eigen::Vector3f min, max;
  Eigen::Vector3f Centre() const { return 0.5f * (min + max); }
};

// Camera frame (optical, z forward): the camera looks straight down at a floor 1 m away (a 1 m
// square sampled at 1 cm) with two boxes standing on it, their surfaces sampled at 5 mm.
std::vector<float> FloorWithBoxes(const std::vector<Box>& boxes) {
  std::vector<float> xyz;
  auto add = [&](float x, float y, float z) { xyz.insert(xyz.end(), {x, y, z}); };
  for (int i = 0; i <= 100; ++i) {
    for (int j = 0; j <= 100; ++j) add(-0.5f + 0.01f * i, -0.5f + 0.01f * j, 1.f);
  }
  constexpr float kPitch = 0.005f;
  for (const Box& b : boxes) {
    const Eigen::Vector3f size = b.max - b.min;
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (float s = 0; s <= size[u] + 1e-6f; s += kPitch) {
        for (float t = 0; t <= size[v] + 1e-6f; t += kPitch) {
          for (float side : {b.min[axis], b.max[axis]}) {
            Eigen::Vector3f p;
            p[axis] = side;
            p[u] = b.min[u] + s;
            p[v] = b.min[v] + t;
            add(p.x(), p.y(), p.z());
          }
        }
      }
    }
  }
  return xyz;
}

const std::vector<Box> kBoxes = {{{-0.3f, -0.2f, 0.9f}, {-0.2f, -0.1f, 1.f}},
                                 {{0.1f, 0.1f, 0.85f}, {0.25f, 0.2f, 1.f}}};

msg::dds_::PointCloud_ CloudSample(uint64_t keyframe, std::vector<float> xyz) {
  msg::dds_::PointCloud_ m;
  m.robot_id(0);
  m.keyframe(keyframe);
  m.stamp_ns(keyframe * 1000000000ull);
  m.xyz(std::move(xyz));
  return m;
}

// The component, a cloud writer and a collector of what the component publishes.
struct Rig {
  std::unique_ptr<dds::Participant> participant = MakeParticipant();
  std::mutex mutex;
  std::vector<msg::dds_::ObjectDetection_> got;
  dds::Reader<DetectionType> reader{*participant, dds::kDiscoveredObjectsTopic,
                                    [this](const msg::dds_::ObjectDetection_& s) {
                                      std::lock_guard<std::mutex> lock(mutex);
                                      got.push_back(s);
                                    }};
  dds::Writer<CloudType> writer{*participant, dds::kPointCloudTopic};
  std::unique_ptr<Component> component;

  explicit Rig(const std::string& params) {
    ComponentOptions o;
    o.robot_id = 0;
    o.name = "object_discovery";
    o.params = Section(params);
    o.participant = participant.get();
    component = ComponentRegistry::Create("object_discovery", o);
    EXPECT_TRUE(writer.WaitForReaders(1, std::chrono::seconds(5)));
  }

  // Spins until `count` detections arrived or 20 s passed; returns them.
  std::vector<msg::dds_::ObjectDetection_> SpinUntil(size_t count) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      component->Spin();
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (got.size() >= count) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    // A little longer: nothing more should come.
    for (int i = 0; i < 10; ++i) {
      component->Spin();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::lock_guard<std::mutex> lock(mutex);
    return got;
  }
};

TEST(ObjectDiscoveryParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(ObjectDiscoveryParams().IsValid(&why)) << why;
  EXPECT_FALSE(ObjectDiscoveryParams().camera.has_value());
}

TEST(ObjectDiscoveryParams, ReadsTheSection) {
  const auto p = ObjectDiscoveryParams::FromParams(
      Section("  cluster_tolerance_m: 0.02\n  min_points: 100\n  "
              "split_stacks: false\n  fx: 500\n  fy: 510\n"
              "  cx: 320\n  cy: 240\n  width: 640\n  height: 480\n"));
  EXPECT_DOUBLE_EQ(p.discovery.cluster_tolerance_m, 0.02);
  EXPECT_EQ(p.discovery.min_points, 100u);
  EXPECT_FALSE(p.discovery.split_stacks);
  ASSERT_TRUE(p.camera.has_value());
  EXPECT_DOUBLE_EQ(p.camera->fy(), 510);
  EXPECT_DOUBLE_EQ(p.camera->cy(), 240);
  EXPECT_EQ(p.camera->width, 640u);
}

TEST(ObjectDiscoveryParams, UnknownKeyIsRejectedNamingIt) {
  try {
    ObjectDiscoveryParams::FromParams(Section("  cluster_tolerance: 0.02\n"));
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cluster_tolerance"), std::string::npos) << e.what();
  }
}

TEST(ObjectDiscoveryParams, InvalidValueNamesTheField) {
  for (const char* bad : {"  cluster_tolerance_m: 0\n", "  fx: 500\n", "  min_points: 0\n",
                          "  max_pending_clouds: 0\n"}) {
    try {
      ObjectDiscoveryParams::FromParams(Section(bad));
      FAIL() << "no exception for " << bad;
    } catch (const ConfigError& e) {
      const std::string field = std::string(bad).substr(2, std::string(bad).find(':') - 2);
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

const CameraInfo kCamera = CameraInfo::Pinhole(640, 480, 500, 500, 320, 240);

bool IsZero(const PixelBox& b) {
  return b.u_min == 0 && b.v_min == 0 && b.u_max == 0 && b.v_max == 0;
}

TEST(ProjectBox, ProjectsTheCornersInFrontAndIsZeroWithoutCamera) {
  const Eigen::Vector3f lo(-0.1f, -0.2f, 1.f), hi(0.1f, 0.2f, 2.f);
  EXPECT_TRUE(IsZero(ProjectBox(lo, hi, std::nullopt)));
  const PixelBox box = ProjectBox(lo, hi, kCamera);
  EXPECT_NEAR(box.u_min, 320 - 50, 1e-4);   // x = -0.1 at z = 1
  EXPECT_NEAR(box.v_min, 240 - 100, 1e-4);  // y = -0.2 at z = 1
  EXPECT_NEAR(box.u_max, 320 + 50, 1e-4);
  EXPECT_NEAR(box.v_max, 240 + 100, 1e-4);
  EXPECT_TRUE(IsZero(ProjectBox(Eigen::Vector3f(-1, -1, -2), Eigen::Vector3f(1, 1, -1), kCamera)));
}

TEST(CentroidCovariance, ShrinksWithPointCountAndIsFlooredWhenFlat) {
  Cloud cloud;
  Segment seg;
  for (int i = 0; i < 100; ++i) {
    cloud.points.emplace_back(0.01f * (i % 10), 0.02f * (i / 10), 1.f);  // flat in z
    seg.indices.push_back(i);
  }
  const Eigen::Matrix3d c = CentroidCovariance(cloud, seg);
  EXPECT_GT(c(1, 1), c(0, 0));
  EXPECT_DOUBLE_EQ(c(2, 2), 1e-6);
  EXPECT_NEAR(c(0, 0), 8.25e-4 / 99, 1e-12);  // sum of squares 0.0825 / (99 * 100)
  seg.indices.resize(10);
  EXPECT_GT(CentroidCovariance(cloud, seg)(0, 0), c(0, 0));
}

TEST(ObjectDiscovery, PublishesOneUnknownObjectPerBoxInOneProcess) {
  Rig rig("  fx: 500\n  fy: 500\n  cx: 320\n  cy: 240\n  width: 640\n  height: 480\n");
  ASSERT_TRUE(rig.writer.Write(CloudSample(7, FloorWithBoxes(kBoxes))));
  const auto got = rig.SpinUntil(2);
  ASSERT_EQ(got.size(), 2u) << rig.component->Status();
  for (const Box& b : kBoxes) {
    const auto it = std::find_if(got.begin(), got.end(), [&](const msg::dds_::ObjectDetection_& d) {
      return std::hypot(d.position()[0] - b.Centre().x(), d.position()[1] - b.Centre().y()) < 0.01;
    });
    ASSERT_NE(it, got.end()) << "no object at box centre " << b.Centre().transpose();
    const auto& d = *it;
    EXPECT_EQ(d.robot_id(), 0u);
    EXPECT_EQ(d.keyframe(), 7u);
    EXPECT_EQ(d.class_id(), 0u);
    EXPECT_EQ(d.class_name(), "unknown");
    EXPECT_EQ(d.score(), 1.0f);
    // The floor-side face is removed with the floor: the centroid lies between it and the top.
    EXPECT_GT(d.position()[2], b.min.z());
    EXPECT_LT(d.position()[2], b.max.z());
    for (int i : {0, 3, 5}) EXPECT_GT(d.covariance()[i], 0.0);
    // Box: contains the centroid's projection, about the true box's projection (the segment
    // stops min_height_m above the floor).
    const double u = 500 * d.position()[0] / d.position()[2] + 320;
    const double v = 500 * d.position()[1] / d.position()[2] + 240;
    EXPECT_LT(d.box()[0], u);
    EXPECT_GT(d.box()[2], u);
    EXPECT_LT(d.box()[1], v);
    EXPECT_GT(d.box()[3], v);
    const PixelBox truth = ProjectBox(b.min, b.max, kCamera);
    EXPECT_NEAR(d.box()[0], truth.u_min, 3.0);
    EXPECT_NEAR(d.box()[1], truth.v_min, 3.0);
    EXPECT_NEAR(d.box()[2], truth.u_max, 3.0);
    EXPECT_NEAR(d.box()[3], truth.v_max, 3.0);
  }
  EXPECT_NE(rig.component->Status().find("1 clouds, 2 objects"), std::string::npos)
      << rig.component->Status();
}

TEST(ObjectDiscovery, CountsHostileCloudsAndKeepsDiscovering) {
  Rig rig("");  // no intrinsics: zero boxes
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> seven(7, 1.f);
  ASSERT_TRUE(rig.writer.Write(CloudSample(0, seven)));  // not a multiple of 3
  ASSERT_TRUE(rig.writer.Write(CloudSample(1, {})));     // empty
  ASSERT_TRUE(rig.writer.Write(CloudSample(2, std::vector<float>(300, nan))));  // NaN only
  std::vector<float> inf(30, std::numeric_limits<float>::infinity());
  ASSERT_TRUE(rig.writer.Write(CloudSample(3, inf)));  // no finite point either
  msg::dds_::PointCloud_ other = CloudSample(4, FloorWithBoxes(kBoxes));
  other.robot_id(3);
  ASSERT_TRUE(rig.writer.Write(other));  // another robot's
  std::vector<float> good = FloorWithBoxes(kBoxes);
  good[0] = nan;  // a few bad points are skipped, not the cloud
  good[4] = std::numeric_limits<float>::infinity();
  ASSERT_TRUE(rig.writer.Write(CloudSample(5, good)));
  testing::internal::CaptureStderr();
  const auto got = rig.SpinUntil(2);
  const std::string err = testing::internal::GetCapturedStderr();
  ASSERT_EQ(got.size(), 2u) << rig.component->Status();
  for (const auto& d : got) {
    EXPECT_EQ(d.keyframe(), 5u);
    EXPECT_TRUE(std::all_of(d.box().begin(), d.box().end(), [](double v) { return v == 0; }));
  }
  const std::string status = rig.component->Status();
  for (const char* want :
       {"1 clouds, 2 objects", "1 malformed", "1 empty", "2 without finite points",
        "1 from other robots", "0 discovery failures", "2 non-finite points"}) {
    EXPECT_NE(status.find(want), std::string::npos) << want << "\n" << status;
  }
  for (const char* want :
       {"PointCloud_ 0 from robot 0 refused: xyz has 7 floats",
        "PointCloud_ 1 from robot 0 refused: no points",
        "PointCloud_ 2 from robot 0 refused: no finite point", "PointCloud_ 4 from robot 3"}) {
    EXPECT_NE(err.find(want), std::string::npos) << want << "\n" << err;
  }
}

}  // namespace
}  // namespace rendezvous::discovery

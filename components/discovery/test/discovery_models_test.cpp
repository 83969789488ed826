// object_discovery in mode `models` over in-process DDS: a box on a floor seen from two
// keyframes becomes one published model; the ObjectModelList_ conversions refuse hostile
// samples with a MessageError naming the field.
#include <gtest/gtest.h>
#include <rendezvous/msg/camera_infoPubSubTypes.h>
#include <rendezvous/msg/detectionsPubSubTypes.h>
#include <rendezvous/msg/keyframesPubSubTypes.h>
#include <rendezvous/msg/object_modelsPubSubTypes.h>
#include <rendezvous/msg/point_cloudPubSubTypes.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/discovery/discovery_component.h"
#include "rendezvous/discovery/model_conversions.h"
#include "rendezvous/idl/camera_info_conversions.h"
#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::discovery {
namespace {

constexpr uint32_t kModelsDomain = 142;
constexpr int kModelsWidth = 160, kModelsHeight = 120;
const Eigen::Vector3d kModelsBoxMin(-0.25, 0.4, 2.0),
    kModelsBoxMax(0.25, 1.0, 2.5);  // on the floor y = 1

CameraInfo ModelsCamera() {
  return CameraInfo::Pinhole(kModelsWidth, kModelsHeight, 100, 100, 80, 60);
}

// Organised camera-frame xyz of the floor and the box from T_odom_camera (ray cast).
std::vector<float> RayCastXyz(const Pose3& T) {
  const CameraInfo K = ModelsCamera();
  std::vector<float> xyz;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < kModelsHeight; ++v) {
    for (int u = 0; u < kModelsWidth; ++u) {
      const Eigen::Vector3d dir_c = K.Backproject(u, v, 1.0);
      const Eigen::Vector3d o = T.t, d = T.R * dir_c;
      double best = d.y() > 1e-9 ? (1.0 - o.y()) / d.y() : std::numeric_limits<double>::infinity();
      double t0 = 0, t1 = best;
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a) {
        if (std::abs(d[a]) < 1e-12) {
          hit = o[a] >= kModelsBoxMin[a] && o[a] <= kModelsBoxMax[a];
          continue;
        }
        double ta = (kModelsBoxMin[a] - o[a]) / d[a], tb = (kModelsBoxMax[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
      if (hit && t0 > 0) best = t0;
      const Eigen::Vector3f p = (dir_c * best).cast<float>();
      const bool ok = std::isfinite(best) && best < 4.0;
      for (int a = 0; a < 3; ++a) xyz.push_back(ok ? p[a] : nan);
    }
  }
  return xyz;
}

std::array<double, 4> BoxOf(const Pose3& T) {
  const CameraInfo K = ModelsCamera();
  std::array<double, 4> b = {1e9, 1e9, -1e9, -1e9};
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p((c & 1) ? kModelsBoxMax.x() : kModelsBoxMin.x(),
                            (c & 2) ? kModelsBoxMax.y() : kModelsBoxMin.y(),
                            (c & 4) ? kModelsBoxMax.z() : kModelsBoxMin.z());
    const Eigen::Vector2d uv = K.Project(T.Inverse() * p);
    b = {std::min(b[0], uv.x()), std::min(b[1], uv.y()), std::max(b[2], uv.x()),
         std::max(b[3], uv.y())};
  }
  return b;
}

struct ModelsRig {
  std::unique_ptr<dds::Participant> participant;
  std::mutex mutex;
  std::vector<msg::dds_::ObjectModelList_> got;
  std::unique_ptr<dds::Reader<msg::dds_::ObjectModelList_PubSubType>> reader;
  std::unique_ptr<dds::Writer<msg::dds_::CameraInfo_PubSubType>> camera;
  std::unique_ptr<dds::Writer<msg::dds_::Keyframe_PubSubType>> keyframes;
  std::unique_ptr<dds::Writer<msg::dds_::PointCloud_PubSubType>> clouds;
  std::unique_ptr<dds::Writer<msg::dds_::ObjectDetection_PubSubType>> detections;
  std::unique_ptr<Component> component;

  ModelsRig() {
    dds::ParticipantOptions o;
    o.domain_id = kModelsDomain;
    o.partitions = {"discovery_models_test_" + std::to_string(::getpid())};
    participant = std::make_unique<dds::Participant>(o);
    reader = std::make_unique<dds::Reader<msg::dds_::ObjectModelList_PubSubType>>(
        *participant, dds::kObjectModelsTopic, [this](const msg::dds_::ObjectModelList_& s) {
          std::lock_guard<std::mutex> lock(mutex);
          got.push_back(s);
        });
    camera = std::make_unique<dds::Writer<msg::dds_::CameraInfo_PubSubType>>(*participant,
                                                                             dds::kCameraInfoTopic);
    keyframes = std::make_unique<dds::Writer<msg::dds_::Keyframe_PubSubType>>(*participant,
                                                                              dds::kKeyframesTopic);
    clouds = std::make_unique<dds::Writer<msg::dds_::PointCloud_PubSubType>>(*participant,
                                                                             dds::kPointCloudTopic);
    detections = std::make_unique<dds::Writer<msg::dds_::ObjectDetection_PubSubType>>(
        *participant, dds::kDetectionsTopic);
    ComponentOptions c;
    c.robot_id = 0;
    c.name = "object_discovery";
    c.params = ParamNode::Parse("object_discovery:\n  mode: models\n").Section("object_discovery");
    c.participant = participant.get();
    component = ComponentRegistry::Create("object_discovery", c);
    EXPECT_TRUE(keyframes->WaitForReaders(1, std::chrono::seconds(5)));
    EXPECT_TRUE(clouds->WaitForReaders(1, std::chrono::seconds(5)));
    EXPECT_TRUE(detections->WaitForReaders(1, std::chrono::seconds(5)));
    EXPECT_TRUE(camera->WaitForReaders(1, std::chrono::seconds(5)));
  }

  // Cloud, detections, then the keyframe (keyframes.idl's order).
  void Play(uint64_t index, const Pose3& T, std::vector<float> xyz, int num_detections = 1,
            std::array<double, 4> box = {0, 0, 0, 0}) {
    msg::dds_::PointCloud_ cloud;
    cloud.robot_id(0);
    cloud.keyframe(index);
    cloud.width(kModelsWidth);
    cloud.height(kModelsHeight);
    cloud.xyz(std::move(xyz));
    EXPECT_TRUE(clouds->Write(cloud));
    for (int i = 0; i < num_detections; ++i) {
      msg::dds_::ObjectDetection_ d;
      d.robot_id(0);
      d.keyframe(index);
      d.score(0.9f);
      d.box(box == std::array<double, 4>{0, 0, 0, 0} ? BoxOf(T) : box);
      EXPECT_TRUE(detections->Write(d));
    }
    msg::dds_::Keyframe_ kf;
    kf.robot_id(0);
    kf.index(index);
    kf.stamp_ns(index * 1000000000ull);
    idl::PutPose(T, &kf.pose());
    kf.num_detections(static_cast<uint32_t>(num_detections));
    EXPECT_TRUE(keyframes->Write(kf));
  }

  std::vector<msg::dds_::ObjectModelList_> SpinUntil(size_t count) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      component->Spin();
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (got.size() >= count) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    for (int i = 0; i < 10; ++i) {
      component->Spin();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::lock_guard<std::mutex> lock(mutex);
    return got;
  }
};

TEST(ObjectDiscoveryModels, ReadsTheModelKeys) {
  const auto p = ObjectDiscoveryParams::FromParams(
      ParamNode::Parse("d:\n  mode: models\n  floor_band_m: 0.04\n  model_voxel_m: 0.02\n"
                       "  descriptor_voxel_m: 0.03\n  max_models: 4\n")
          .Section("d"));
  EXPECT_EQ(p.mode, DiscoveryMode::kModels);
  EXPECT_DOUBLE_EQ(p.modeling.floor_band_m, 0.04);
  EXPECT_DOUBLE_EQ(p.modeling.modeler.voxel_size_m, 0.02);
  EXPECT_DOUBLE_EQ(p.descriptor_voxel_m, 0.03);
  EXPECT_EQ(p.max_models, 4);
  EXPECT_THROW(
      ObjectDiscoveryParams::FromParams(ParamNode::Parse("d:\n  mode: boxes\n").Section("d")),
      ConfigError);
  EXPECT_FALSE(p.clocked);
  try {
    ObjectDiscoveryParams::FromParams(ParamNode::Parse("d:\n  clocked: true\n").Section("d"));
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("clocked needs mode models"), std::string::npos)
        << e.what();
  }
  try {
    ObjectDiscoveryParams::FromParams(ParamNode::Parse("d:\n  max_models: 17\n").Section("d"));
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_models"), std::string::npos) << e.what();
  }
}

TEST(ObjectDiscoveryModels, PublishesTheBoxModelFromTwoKeyframes) {
  ModelsRig rig;
  EXPECT_TRUE(rig.camera->Write(idl::ToIdl(0, ModelsCamera())));
  const Pose3 T0, T1(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, 0, 0.2));
  rig.Play(0, T0, RayCastXyz(T0));
  rig.Play(1, T1, RayCastXyz(T1));
  const auto got = rig.SpinUntil(2);
  ASSERT_EQ(got.size(), 2u) << rig.component->Status();
  const ModelList list = CheckedModelList(got.back());
  EXPECT_EQ(list.keyframe, 1u);
  ASSERT_EQ(list.objects.size(), 1u);
  const ModelDescriptor& d = list.objects[0];
  EXPECT_EQ(d.keyframes, (std::vector<uint32_t>{0, 1}));
  EXPECT_NEAR(d.up_odom.y(), -1.0, 5e-3);  // optical y points down
  EXPECT_GT(d.NumPoints(), 100u);
  for (const auto& p : DescriptorPoints(d)) {
    const Eigen::Vector3d q = d.T_odom_object * p.cast<double>();
    EXPECT_TRUE((q.array() >= kModelsBoxMin.array() - 0.03).all() &&
                (q.array() <= kModelsBoxMax.array() + 0.03).all())
        << q.transpose();
  }
  EXPECT_NE(rig.component->Status().find("2 keyframes modelled, 2 segments, 1 models"),
            std::string::npos)
      << rig.component->Status();
}

TEST(ObjectDiscoveryModels, RefusesHostileSamplesAndKeepsModelling) {
  ModelsRig rig;
  EXPECT_TRUE(rig.camera->Write(idl::ToIdl(0, ModelsCamera())));
  const Pose3 T0;
  // Truncated cloud (not a multiple of 3), a non-finite box, then a good keyframe.
  std::vector<float> truncated = RayCastXyz(T0);
  truncated.pop_back();
  rig.Play(0, T0, truncated);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  rig.Play(1, T0, RayCastXyz(T0), 1, {nan, 0, 10, 10});
  rig.Play(2, T0, RayCastXyz(T0));
  const auto got = rig.SpinUntil(1);
  ASSERT_EQ(got.size(), 1u) << rig.component->Status();
  EXPECT_EQ(got[0].keyframe(), 2u);
  const std::string status = rig.component->Status();
  EXPECT_NE(status.find("1 malformed"), std::string::npos) << status;
  EXPECT_NE(status.find("non-finite box"), std::string::npos) << status;
}

msg::dds_::ObjectModelList_ GoodList() {
  ModelDescriptor d;
  d.id = 0;
  d.xyz_mm = {1, 2, 3, 4, 5, 6};
  d.keyframes = {0};
  ModelList list;
  list.objects = {d};
  return ToIdl(list);
}

std::string RefusalOf(const msg::dds_::ObjectModelList_& m) {
  try {
    CheckedModelList(m);
  } catch (const MessageError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelConversions, RoundTripAndHostileSamples) {
  EXPECT_EQ(CheckedModelList(GoodList()).objects.at(0).NumPoints(), 2u);
  auto m = GoodList();
  m.objects()[0].xyz_mm().pop_back();
  EXPECT_NE(RefusalOf(m).find("objects[0]"), std::string::npos) << RefusalOf(m);
  EXPECT_NE(RefusalOf(m).find("multiple of 3"), std::string::npos) << RefusalOf(m);
  m = GoodList();
  m.objects()[0].pose().quaternion()[3] = 5;
  EXPECT_NE(RefusalOf(m).find("pose"), std::string::npos) << RefusalOf(m);
  m = GoodList();
  m.objects()[0].up()[2] = std::numeric_limits<double>::infinity();
  EXPECT_NE(RefusalOf(m).find("up"), std::string::npos) << RefusalOf(m);
  m = GoodList();
  m.floor()[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(RefusalOf(m).find("floor"), std::string::npos) << RefusalOf(m);
  m = GoodList();
  m.objects().resize(kMaxListObjects + 1, m.objects()[0]);
  EXPECT_NE(RefusalOf(m).find("above the limit"), std::string::npos) << RefusalOf(m);
}

// A 8 x 6 camera seen at cloud stride 2 (4 x 3 cloud), view stride 2: one view pixel per cloud
// point, intrinsics halved, depth in millimetres, beyond max depth dropped.
KeyframeView SmallView() {
  const CameraInfo K = CameraInfo::Pinhole(8, 6, 10.0, 12.0, 3.5, 2.5);
  Cloud c;
  c.width = 4;
  c.height = 3;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 12; ++i)
    c.points.emplace_back(0.f, 0.f, i == 5 ? nan : (i == 6 ? 9.0f : 1.0f + 0.001f * i));
  KeyframeView v = MakeKeyframeView(c, K, 2, 6.0, {{0.1f, -0.2f, 1.5f}});
  v.robot = 0;
  v.keyframe = 4;
  return v;
}

TEST(KeyframeViews, SubsampleTheCloudOnTheCameraGrid) {
  const KeyframeView v = SmallView();
  EXPECT_EQ(v.width, 4u);
  EXPECT_EQ(v.height, 3u);
  EXPECT_DOUBLE_EQ(v.fx, 5.0);
  EXPECT_DOUBLE_EQ(v.cy, 1.25);
  EXPECT_EQ(v.depth_mm[0], 1000);
  EXPECT_EQ(v.depth_mm[4], 1004);
  EXPECT_EQ(v.depth_mm[5], 0);  // no depth
  EXPECT_EQ(v.depth_mm[6], 0);  // beyond 6 m
  EXPECT_EQ(v.segment_mm, (std::vector<int16_t>{100, -200, 1500}));
  EXPECT_NO_THROW(Validate(v));
  EXPECT_EQ(PayloadBytes(v), 132u + 12u * 2u + 3u * 2u);
}

TEST(KeyframeViews, RoundTripAndHostileSamples) {
  const KeyframeView v = SmallView();
  const KeyframeView back = CheckedKeyframeView(ToIdl(v));
  EXPECT_EQ(back.depth_mm, v.depth_mm);
  EXPECT_EQ(back.segment_mm, v.segment_mm);
  EXPECT_DOUBLE_EQ(back.fy, v.fy);
  auto refusal = [](const msg::dds_::ObjectView_& m) -> std::string {
    try {
      CheckedKeyframeView(m);
    } catch (const MessageError& e) {
      return e.what();
    }
    return "";
  };
  auto m = ToIdl(v);
  m.depth_mm().pop_back();
  EXPECT_NE(refusal(m).find("depth values"), std::string::npos) << refusal(m);
  EXPECT_NE(refusal(m).find("keyframe 4"), std::string::npos) << refusal(m);
  m = ToIdl(v);
  m.segment_mm().pop_back();
  EXPECT_NE(refusal(m).find("multiple of 3"), std::string::npos) << refusal(m);
  m = ToIdl(v);
  m.intrinsics()[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(refusal(m).find("focal"), std::string::npos) << refusal(m);
  m = ToIdl(v);
  m.pose().quaternion()[0] = 3;
  EXPECT_NE(refusal(m).find("pose"), std::string::npos) << refusal(m);
  m = ToIdl(v);
  m.width(0);
  EXPECT_NE(refusal(m).find("empty"), std::string::npos) << refusal(m);
  m = ToIdl(v);
  m.model(-7);
  EXPECT_NE(refusal(m).find("model"), std::string::npos) << refusal(m);
}

}  // namespace
}  // namespace rendezvous::discovery

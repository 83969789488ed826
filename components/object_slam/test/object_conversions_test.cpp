// The object mapper's wire types: what Fast DDS serialises, and hostile samples.
#include "object_conversions.h"

#include <gtest/gtest.h>
#include <rendezvous/msg/local_mapPubSubTypes.h>
#include <rendezvous/msg/loop_closurePubSubTypes.h>

#include <cmath>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/object_slam/symmetry.h"

namespace rendezvous::object_slam {
namespace {

LocalMapPart Part(size_t nodes, size_t objects) {
  LocalMapPart p;
  p.from_robot = 3;
  p.version = 7;
  p.part = 1;
  p.parts = 2;
  p.stamp_ns = 123456789;
  for (size_t i = 0; i < nodes; ++i) {
    optimizer::LocalMapNode n;
    n.index = 40 + i;
    n.T_odom_node = Pose3(Rz(0.1 * i), Eigen::Vector3d(i, 2, 0));
    n.covariance = Matrix6::Identity() * 1e-3 * i;
    p.nodes.push_back(n);
  }
  for (size_t i = 0; i < objects; ++i) {
    SensedObject o;
    o.node = 40 + i % (nodes ? nodes : 1);
    o.landmark = 9 + i;
    o.class_id = static_cast<uint32_t>(i % 2);
    o.T_node_object = Pose3(Rz(-0.3), Eigen::Vector3d(1, i, 0.4));
    o.information = Matrix6::Identity() * 100;
    p.objects.push_back(o);
  }
  return p;
}

TEST(ObjectConversions, LocalMapEncodedSizeIsWhatFastDdsSerialises) {
  msg::dds_::LocalMap_PubSubType type;
  for (size_t n = 0; n < 4; ++n) {
    for (size_t o = 0; o < 4; ++o) {
      msg::dds_::LocalMap_ sample = ToIdl(Part(n, o));
      eprosima::fastrtps::rtps::SerializedPayload_t payload(65000);
      ASSERT_TRUE(type.serialize(&sample, &payload));
      EXPECT_EQ(payload.length, EncodedSize(Part(n, o))) << n << " nodes, " << o << " objects";
    }
  }
}

TEST(ObjectConversions, LocalMapRoundTripsAndRejectsHostileSamples) {
  const LocalMapPart p = Part(3, 2);
  const LocalMapPart back = FromIdl(ToIdl(p), 2);
  EXPECT_EQ(back.from_robot, 3u);
  EXPECT_EQ(back.version, 7u);
  EXPECT_EQ(back.part, 1u);
  EXPECT_EQ(back.parts, 2u);
  EXPECT_EQ(back.stamp_ns, 123456789u);
  ASSERT_EQ(back.nodes.size(), 3u);
  ASSERT_EQ(back.objects.size(), 2u);
  EXPECT_EQ(back.objects[1].landmark, 10u);
  EXPECT_LT((back.nodes[2].covariance - p.nodes[2].covariance).norm(), 1e-15);
  EXPECT_LT((back.objects[1].T_node_object.t - p.objects[1].T_node_object.t).norm(), 1e-12);

  auto expect_error = [](const msg::dds_::LocalMap_& m, const std::string& field) {
    try {
      FromIdl(m, 2);
      ADD_FAILURE() << "accepted a sample with a bad " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  msg::dds_::LocalMap_ m = ToIdl(p);
  m.nodes()[1].pose().quaternion()[3] = std::nan("");
  expect_error(m, "nodes[1].pose");
  m = ToIdl(p);
  m.nodes()[2].covariance()[0] = -1.0;  // not positive semi-definite
  expect_error(m, "nodes[2]");
  m = ToIdl(p);
  m.objects()[0].class_id(5);
  expect_error(m, "objects[0].class_id");
  m = ToIdl(p);
  m.objects()[1].information()[0] = 0.0;
  m.objects()[1].information()[6] = 0.0;
  expect_error(m, "objects[1].information");
}

TEST(ObjectConversions, LoopClosuresCarryPoseAndObjectKeys) {
  RelativePoseFactor pose_edge;
  pose_edge.from = Key::Pose(0, 12);
  pose_edge.to = Key::Pose(2, 30);
  RelativePoseFactor object_edge;
  object_edge.from = Key::Object(0, 1);
  object_edge.to = Key::Object(2, 4);
  const auto back = FromIdl(ToIdl(0, 2, {pose_edge, object_edge}));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].from, pose_edge.from);
  EXPECT_EQ(back[0].to, pose_edge.to);
  EXPECT_EQ(back[1].from, object_edge.from);
  EXPECT_EQ(back[1].to, object_edge.to);
  auto m = ToIdl(0, 2, {pose_edge});
  m.factors()[0].to_key().kind(7);
  EXPECT_THROW(FromIdl(m), Error);
}

}  // namespace
}  // namespace rendezvous::object_slam

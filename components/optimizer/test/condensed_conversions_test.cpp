#include "condensed_conversions.h"

#include <gtest/gtest.h>
#include <rendezvous/msg/condensedPubSubTypes.h>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {
namespace {

CondensedPart Part(size_t factors) {
  CondensedPart p;
  p.from_robot = 2;
  p.to_robot = 5;
  p.version = 9;
  p.part = 1;
  p.parts = 3;
  p.gauge = Key::Pose(2, 40);
  for (size_t k = 0; k < factors; ++k) {
    RelativePoseFactor f;
    f.from = p.gauge;
    f.to = Key::Pose(2, 41 + k);
    f.T_from_to.t = Eigen::Vector3d(1.0 + k, -2.0, 0.5);
    f.information = Matrix6::Identity() * (10.0 + k);
    f.information(0, 1) = f.information(1, 0) = 0.5;
    p.factors.push_back(f);
  }
  return p;
}

TEST(CondensedConversions, EncodedSizeIsWhatFastDdsSerialises) {
  msg::dds_::CondensedGraph_PubSubType type;
  for (size_t n = 0; n < 8; ++n) {
    msg::dds_::CondensedGraph_ sample = ToIdl(Part(n));
    EXPECT_EQ(type.getSerializedSizeProvider(&sample)(), EncodedSize(Part(n))) << n << " factors";
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize > 0 ? 65000 : 65000);
    ASSERT_TRUE(type.serialize(&sample, &payload));
    EXPECT_EQ(payload.length, EncodedSize(Part(n))) << n << " factors";
  }
  msg::dds_::MatchedNodes_PubSubType matched_type;
  for (size_t n = 0; n < 6; ++n) {
    MatchedNodesPart m;
    for (size_t k = 0; k < n; ++k) m.nodes.push_back(k % 2 ? Key::Object(5, k) : Key::Pose(5, k));
    msg::dds_::MatchedNodes_ sample = ToIdl(m);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(65000);
    ASSERT_TRUE(matched_type.serialize(&sample, &payload));
    EXPECT_EQ(payload.length, EncodedSize(m)) << n << " indices";
  }
}

TEST(CondensedConversions, RoundTripsAndRejectsHostileSamples) {
  const CondensedPart p = Part(2);
  const CondensedPart back = FromIdl(ToIdl(p));
  EXPECT_EQ(back.from_robot, 2u);
  EXPECT_EQ(back.to_robot, 5u);
  EXPECT_EQ(back.version, 9u);
  EXPECT_EQ(back.part, 1u);
  EXPECT_EQ(back.parts, 3u);
  EXPECT_EQ(back.gauge, p.gauge);
  ASSERT_EQ(back.factors.size(), 2u);
  EXPECT_EQ(back.factors[1].to, Key::Pose(2, 42));
  EXPECT_LT((back.factors[1].information - p.factors[1].information).norm(), 1e-12);
  EXPECT_LT((back.factors[1].T_from_to.t - p.factors[1].T_from_to.t).norm(), 1e-12);

  msg::dds_::CondensedGraph_ hostile = ToIdl(p);
  hostile.factors()[1].information()[0] = std::nan("");
  try {
    FromIdl(hostile);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("factors[1].information"), std::string::npos) << e.what();
  }
  hostile = ToIdl(p);
  hostile.factors()[0].mean().quaternion()[3] = 3.0;
  EXPECT_THROW(FromIdl(hostile), Error);
  hostile = ToIdl(p);
  hostile.part(3);
  EXPECT_THROW(FromIdl(hostile), Error);
  msg::dds_::MatchedNodes_ m;
  m.parts(0);
  EXPECT_THROW(FromIdl(m), Error);
  hostile = ToIdl(p);
  hostile.factors()[1].to_key().kind(7);
  try {
    FromIdl(hostile);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("factors[1].to_key: kind 7"), std::string::npos)
        << e.what();
  }
  // Object landmarks keep their kind across the wire.
  CondensedPart objects = Part(1);
  objects.factors[0].to = Key::Object(2, 9);
  EXPECT_EQ(FromIdl(ToIdl(objects)).factors[0].to, Key::Object(2, 9));
  MatchedNodesPart mixed;
  mixed.to_robot = 4;
  mixed.nodes = {Key::Pose(4, 1), Key::Object(4, 1)};
  EXPECT_EQ(FromIdl(ToIdl(mixed)).nodes, mixed.nodes);
}

}  // namespace
}  // namespace rendezvous::optimizer

#include <gtest/gtest.h>
#include <rendezvous/msg/cloud_chunkPubSubTypes.h>

#include "chunk_conversions.h"

namespace rendezvous::cloud_exchange {
namespace {

uint64_t Serialized(const msg::dds_::CloudChunk_& m) {
  msg::dds_::CloudChunk_PubSubType type;
  return type.getSerializedSizeProvider(const_cast<msg::dds_::CloudChunk_*>(&m))();
}

TEST(CloudChunkIdl, FullChunkIsAtMost1400BytesSerialized) {
  Chunk c;
  c.robot_id = 1;
  c.total = 1;
  c.xyz.assign(kMaxFloatsPerChunk, 1.0f);
  const auto m = ToIdl(c);
  EXPECT_LE(Serialized(m), 1400u);
  EXPECT_EQ(Serialized(m), ChunkSerializedBytes(kMaxFloatsPerChunk));
  // The type's own bound (what Fast DDS allocates per sample) too.
  msg::dds_::CloudChunk_PubSubType type;
  EXPECT_LE(type.m_typeSize, 1400u + 4u);  // m_typeSize counts 4 bytes of alignment padding
}

TEST(CloudChunkIdl, CoreSizeArithmeticMatchesTheWireType) {
  for (size_t n : {0u, 3u, 30u, 336u}) {
    Chunk c;
    c.xyz.assign(n, 0.5f);
    EXPECT_EQ(Serialized(ToIdl(c)), ChunkSerializedBytes(n)) << n << " floats";
  }
}

TEST(CloudChunkIdl, RoundTripKeepsEveryField) {
  Chunk c{3, 4, 5, 6, 7, 8, {1.f, 2.f, 3.f}};
  const Chunk d = FromIdl(ToIdl(c));
  EXPECT_EQ(d.robot_id, 3u);
  EXPECT_EQ(d.to_robot, 4u);
  EXPECT_EQ(d.transfer, 5u);
  EXPECT_EQ(d.index, 6u);
  EXPECT_EQ(d.total, 7u);
  EXPECT_EQ(d.total_points, 8u);
  EXPECT_EQ(d.xyz, c.xyz);
}

// fastddsgen 2.3 does not enforce the sequence bound when serializing, so an oversized sample
// can reach a reader: the receiver's own check refuses it.
TEST(CloudChunkIdl, OversizedSampleIsRejectedByTheReceiver) {
  Chunk c;
  c.robot_id = 2;
  c.to_robot = 1;
  c.transfer = 1;
  c.total = 1;
  c.xyz.assign(kMaxFloatsPerChunk + 3, 0.f);
  const auto m = ToIdl(c);
  CloudReceiver rx(1);
  try {
    rx.Add(FromIdl(m), Serialized(m), 0.0);
    FAIL() << "accepted an oversized chunk";
  } catch (const ChunkError& e) {
    EXPECT_EQ(e.field(), "xyz") << e.what();
  }
}

}  // namespace
}  // namespace rendezvous::cloud_exchange

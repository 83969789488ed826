#include "rendezvous/cloud_exchange/cloud_transfer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "rendezvous/radio/channel.h"

namespace rendezvous::cloud_exchange {
namespace {

std::vector<Eigen::Vector3f> Grid(int n) {  // n points, one per 5 cm voxel
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < n; ++i)
    pts.emplace_back(0.025f + 0.05f * (i % 100), 0.025f + 0.05f * (i / 100), 0.025f);
  return pts;
}

TEST(ExchangeParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(ExchangeParams().IsValid(&why)) << why;
}

TEST(ExchangeParams, BadVoxelNamesTheField) {
  try {
    ExchangeParams::FromParams(ParamNode::Parse("voxel_m: 0", "test.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("voxel_m"), std::string::npos) << e.what();
  }
}

TEST(MakeChunks, EveryChunkFitsTheRadioSample) {
  const auto chunks = MakeChunks(0, 1, 1, Grid(1000));
  ASSERT_EQ(chunks.size(), (1000 + kMaxPointsPerChunk - 1) / kMaxPointsPerChunk);
  size_t points = 0;
  for (const auto& c : chunks) {
    EXPECT_LE(ChunkSerializedBytes(c.xyz.size()), 1400u);
    EXPECT_EQ(c.total, chunks.size());
    EXPECT_EQ(c.total_points, 1000u);
    points += c.xyz.size() / 3;
  }
  EXPECT_EQ(points, 1000u);
  EXPECT_LE(ChunkSerializedBytes(kMaxFloatsPerChunk), 1400u);
}

TEST(MakeChunks, EmptyCloudIsOneEmptyChunk) {
  const auto chunks = MakeChunks(0, 1, 1, {});
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_TRUE(chunks[0].xyz.empty());
  CloudReceiver rx(1);
  EXPECT_EQ(rx.Add(chunks[0], 32, 0.0), CloudReceiver::Added::kCompleted);
}

TEST(CloudSender, SnapshotIsVoxelFilteredInTheOdometryFrame) {
  CloudSender tx(0, {});
  const Pose3 T(Eigen::Matrix3d::Identity(), Eigen::Vector3d(10, 0, 0));
  tx.AddKeyframe(0, T, {{0.01f, 0.f, 0.f}, {0.02f, 0.f, 0.f}});
  tx.AddKeyframe(1, T, {{0.03f, 0.f, 0.f}});  // same voxel, another keyframe
  const auto s = tx.Snapshot();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].x(), 10.02f, 1e-5);
}

TEST(CloudSender, PacesChunksAtTheLinkRate) {
  CloudSender tx(0, {});
  tx.AddKeyframe(0, Pose3(), Grid(5000));
  tx.LinkUp(1, 0.0, 10000.0);
  uint64_t bytes = 0;
  for (int k = 0; k < 8; ++k) {  // 2 s of 0.25 s steps
    for (const auto& c : tx.Step(0.25 * k)) bytes += ChunkSerializedBytes(c.xyz.size());
  }
  // 2 s at 10 kB/s, plus at most one step's worth handed ahead.
  EXPECT_GE(bytes, 20000u - 1400u);
  EXPECT_LE(bytes, 20000u + 2500u + 1400u);
}

TEST(CloudSender, UnlimitedLinkTakesEverythingAtOnce) {
  CloudSender tx(0, {});
  tx.AddKeyframe(0, Pose3(), Grid(1000));
  tx.LinkUp(1, 0.0, 0.0);
  EXPECT_EQ(tx.Step(0.0).size(), tx.transfers().at(1).chunks.size());
}

// The sender against the radio's own link queue (radio::LinkQueue, dropped when the link goes
// down), the receiver behind it: the transfer survives two meetings.
TEST(CloudSender, ResumesAtTheNextMeetingThroughTheRadioQueue) {
  CloudSender tx(0, {});
  tx.AddKeyframe(0, Pose3(), Grid(3000));
  CloudReceiver rx(1);
  radio::LinkQueue<Chunk> link(10000.0);
  const double step = 0.25;
  auto up = [](double t) { return t < 2.0 || (t >= 10.0 && t < 30.0); };
  bool was_up = false;
  for (int k = 0; k < 160; ++k) {
    const double t = step * k;
    // Deliver phase: link events (the radio drops its queue when the link goes down).
    if (up(t) != was_up) {
      was_up = up(t);
      if (was_up) {
        tx.LinkUp(1, t, 10000.0);
        rx.LinkUp(0, t);
      } else {
        link.Drop(t);
        tx.LinkDown(1, t);
      }
    }
    // Map phase, then the send phase.
    for (auto& c : tx.Step(t)) link.Push(c, ChunkSerializedBytes(c.xyz.size()), t);
    if (was_up) {
      for (auto& item : link.Ready(t)) rx.Add(item.sample, item.bytes, t);
    }
  }
  const auto& in = rx.incoming().at(0);
  ASSERT_TRUE(in.complete());
  EXPECT_GT(in.complete_s, 10.0);  // needed the second meeting
  EXPECT_EQ(rx.Cloud(0).size(), 3000u);
  const auto& tr = tx.transfers().at(1);
  EXPECT_GT(tr.rewound_chunks, 0u);
  // What crossed is what was handed minus what the radio dropped; no chunk was lost for good.
  EXPECT_LE(in.bytes, tr.handed_bytes);
  EXPECT_GE(in.bytes, tr.bytes);
}

TEST(CloudReceiver, ReassemblesOutOfOrderWithDuplicates) {
  auto chunks = MakeChunks(2, 1, 1, Grid(1000));
  std::mt19937 rng(3);
  std::shuffle(chunks.begin(), chunks.end(), rng);
  CloudReceiver rx(1);
  int completed = 0, duplicates = 0;
  for (size_t i = 0; i < chunks.size(); ++i) {
    if (i % 3 == 0) duplicates += rx.Add(chunks[i], 100, 1.0) == CloudReceiver::Added::kDuplicate;
    completed += rx.Add(chunks[i], 100, 2.0) == CloudReceiver::Added::kCompleted;
  }
  EXPECT_EQ(completed, 1);
  const auto& in = rx.incoming().at(2);
  EXPECT_EQ(in.duplicates, (chunks.size() + 2) / 3);
  EXPECT_EQ(in.bytes, 100 * (chunks.size() + in.duplicates));
  auto cloud = rx.Cloud(2);
  const auto grid = Grid(1000);
  ASSERT_EQ(cloud.size(), grid.size());
  for (size_t i = 0; i < grid.size(); ++i) EXPECT_EQ(cloud[i], grid[i]);
}

TEST(CloudReceiver, MissingChunkLeavesTheTransferIncomplete) {
  auto chunks = MakeChunks(2, 1, 1, Grid(1000));
  CloudReceiver rx(1);
  for (size_t i = 1; i < chunks.size(); ++i) rx.Add(chunks[i], 100, 1.0);
  EXPECT_FALSE(rx.incoming().at(2).complete());
  EXPECT_TRUE(rx.Cloud(2).empty());
  EXPECT_EQ(rx.Add(chunks[0], 100, 3.0), CloudReceiver::Added::kCompleted);
  EXPECT_DOUBLE_EQ(rx.incoming().at(2).complete_s, 3.0);
}

TEST(CloudReceiver, NewerTransferReplacesOlderOneAndOlderIsStale) {
  CloudReceiver rx(1);
  const auto old_chunks = MakeChunks(2, 1, 1, Grid(500));
  const auto new_chunks = MakeChunks(2, 1, 2, Grid(200));
  rx.Add(old_chunks[0], 10, 0.0);
  for (const auto& c : new_chunks) rx.Add(c, 10, 1.0);
  EXPECT_EQ(rx.Add(old_chunks[1], 10, 2.0), CloudReceiver::Added::kStale);
  EXPECT_EQ(rx.Cloud(2).size(), 200u);
}

// Hostile chunks: each is refused with the field named, and leaves the state as it was.
void ExpectRejected(Chunk c, const std::string& field) {
  CloudReceiver rx(1);
  try {
    rx.Add(c, 10, 0.0);
    FAIL() << "accepted a chunk with a bad " << field;
  } catch (const ChunkError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find("CloudChunk_ from robot"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(rx.incoming().empty());
}

TEST(CloudReceiver, RejectsHostileChunksNamingTheField) {
  const Chunk good = MakeChunks(2, 1, 1, Grid(300))[0];
  Chunk c = good;
  c.to_robot = 5;
  ExpectRejected(c, "to_robot");
  c = good;
  c.robot_id = 1;
  c.to_robot = 1;
  ExpectRejected(c, "robot_id");
  c = good;
  c.total = 0;
  ExpectRejected(c, "total");
  c = good;
  c.total = kMaxChunksPerTransfer + 1;
  ExpectRejected(c, "total");
  c = good;
  c.index = c.total;
  ExpectRejected(c, "index");
  c = good;
  c.xyz.resize(kMaxFloatsPerChunk + 3, 0.f);
  ExpectRejected(c, "xyz");
  c = good;
  c.xyz.pop_back();
  ExpectRejected(c, "xyz");
  c = good;
  c.xyz[4] = std::numeric_limits<float>::quiet_NaN();
  ExpectRejected(c, "xyz");
  c = good;
  c.total_points = c.total * kMaxPointsPerChunk + 1;
  ExpectRejected(c, "total_points");
  c = good;
  c.transfer = 0;
  ExpectRejected(c, "transfer");
}

TEST(CloudReceiver, RejectsAChunkThatContradictsItsTransfer) {
  const auto chunks = MakeChunks(2, 1, 1, Grid(300));
  CloudReceiver rx(1);
  rx.Add(chunks[0], 10, 0.0);
  Chunk c = chunks[1];
  c.total += 1;
  EXPECT_THROW(rx.Add(c, 10, 0.0), ChunkError);
  c = chunks[1];
  c.total_points -= 1;
  EXPECT_THROW(rx.Add(c, 10, 0.0), ChunkError);
  EXPECT_EQ(rx.incoming().at(2).received, 1u);
}

TEST(CloudReceiver, RejectsATransferWhosePointsDoNotAddUp) {
  auto chunks = MakeChunks(2, 1, 1, Grid(300));
  chunks.back().xyz.resize(chunks.back().xyz.size() - 3);  // one point short of total_points
  CloudReceiver rx(1);
  for (size_t i = 0; i + 1 < chunks.size(); ++i) rx.Add(chunks[i], 10, 0.0);
  try {
    rx.Add(chunks.back(), 10, 0.0);
    FAIL();
  } catch (const ChunkError& e) {
    EXPECT_EQ(e.field(), "total_points") << e.what();
  }
  EXPECT_FALSE(rx.incoming().at(2).complete());
}

}  // namespace
}  // namespace rendezvous::cloud_exchange

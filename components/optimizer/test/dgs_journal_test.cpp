// DgsJournal: a robot that dies mid-run and comes back from its journal ends with exactly the
// estimate of a team where nobody died; damaged journals give errors naming the file.
#include "rendezvous/optimizer/dgs_journal.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/dgs.h"
#include "rendezvous/simulator/grid_world.h"

namespace rendezvous::optimizer {
namespace {

std::string TempJournalPath(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("rendezvous_" + name + ".bin");
  std::filesystem::remove(path);
  return path.string();
}

struct JournalParcel {
  uint32_t to;
  bool is_status;
  SeparatorMessage iterate;
  DgsStatusMessage status;
};

// Runs the team in lockstep ticks. With `victim` >= 0, that robot journals what it receives;
// at tick `kill_at` its node is destroyed, messages for it are lost for `down_ticks`, then a
// new node replays the journal. Returns every robot's estimate by key.
std::map<Key, Pose3> RunTeamWithCrash(const PoseGraph& graph, const DgsParams& base, int victim,
                                      int kill_at, int down_ticks, const std::string& journal_path,
                                      size_t* replayed = nullptr, int* ticks = nullptr) {
  const auto team = graph.RobotIds();
  const Key anchor = TeamAnchor(graph);
  DgsParams params = base;
  params.robot_order = FlaggedOrder(graph, anchor.robot_id);
  std::map<uint32_t, std::unique_ptr<DgsNode>> nodes;
  auto make = [&](uint32_t r) {
    return std::make_unique<DgsNode>(r, LocalGraph(graph, r), team, anchor, params);
  };
  for (uint32_t r : team) nodes[r] = make(r);
  std::unique_ptr<DgsJournal> journal;
  if (victim >= 0) journal = std::make_unique<DgsJournal>(journal_path);
  std::deque<JournalParcel> in_flight;
  auto post = [&](const DgsOutbox& box) {
    for (const auto& m : box.iterates) in_flight.push_back({m.to_robot, false, m, {}});
    for (const auto& s : box.statuses) {
      for (uint32_t r : team)
        if (r != s.robot) in_flight.push_back({r, true, {}, s});
    }
  };
  int down_until = -1;
  for (int tick = 0; tick < 100000; ++tick) {
    bool all_done = true;
    for (auto& [r, n] : nodes) all_done = all_done && n && n->done();
    if (all_done) {
      if (ticks) *ticks = tick;
      break;
    }
    if (tick == kill_at && victim >= 0) {
      nodes[victim].reset();
      journal.reset();
      down_until = tick + down_ticks;
    }
    if (tick == down_until) {
      journal = std::make_unique<DgsJournal>(journal_path);
      nodes[victim] = make(victim);
      const DgsJournalContents& old = journal->recovered();
      if (replayed) *replayed = old.entries.size();
      post(ReplayJournal(old, nodes[victim].get()));
    }
    std::deque<JournalParcel> now;
    now.swap(in_flight);
    for (const JournalParcel& p : now) {
      DgsNode* n = nodes[p.to].get();
      if (n == nullptr) continue;  // down: lost
      if (p.is_status) {
        n->Receive(p.status);
        if (static_cast<int>(p.to) == victim) journal->Append(p.status);
      } else {
        n->Receive(p.iterate);
        if (static_cast<int>(p.to) == victim) journal->Append(p.iterate);
      }
    }
    if (journal) journal->Flush();
    bool progressed = false;
    for (auto& [r, n] : nodes) {
      if (!n) continue;
      DgsOutbox box = n->Step();
      progressed = progressed || !box.empty();
      post(box);
    }
    if (!progressed && in_flight.empty()) {
      for (auto& [r, n] : nodes)
        if (n) post(n->Republish());
    }
  }
  std::map<Key, Pose3> out;
  for (auto& [r, n] : nodes) {
    EXPECT_TRUE(n && n->done()) << "robot " << r << " did not finish, waiting for "
                                << (n ? n->WaitingFor() : "(down)");
    if (!n) continue;
    for (const auto& [k, p] : n->Estimate()) out[k] = p;
  }
  return out;
}

void ExpectIdenticalEstimates(const std::map<Key, Pose3>& a, const std::map<Key, Pose3>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [k, p] : a) {
    ASSERT_TRUE(b.count(k));
    EXPECT_EQ(p.Matrix(), b.at(k).Matrix()) << "pose " << k.robot_id << ":" << k.index;
  }
}

TEST(DgsJournal, RobotKilledMidRunResumesToTheSameEstimate) {
  const PoseGraph g = simulator::GridGraph(4, 3, 5);
  int ticks = 0;
  const auto reference = RunTeamWithCrash(g, DgsParams(), -1, -1, 0, "", nullptr, &ticks);
  ASSERT_GT(ticks, 10);
  // Early, in the middle and near the end of the run.
  for (int kill_at : {2, ticks / 2, ticks - 3}) {
    const std::string path = TempJournalPath("kill_" + std::to_string(kill_at));
    size_t replayed = 0;
    const auto resumed = RunTeamWithCrash(g, DgsParams(), 2, kill_at, 7, path, &replayed);
    EXPECT_GT(replayed, 0u) << "kill at tick " << kill_at;
    ExpectIdenticalEstimates(resumed, reference);
    std::filesystem::remove(path);
  }
}

TEST(DgsJournal, RefinementResumesToTheSameEstimate) {
  const PoseGraph g = simulator::GridGraph(3, 3, 5);
  DgsParams p;
  p.refine = true;
  int ticks = 0;
  const auto reference = RunTeamWithCrash(g, p, -1, -1, 0, "", nullptr, &ticks);
  for (int kill_at : {ticks / 2, ticks * 3 / 4, ticks - 5}) {
    const std::string path = TempJournalPath("refine_" + std::to_string(kill_at));
    size_t replayed = 0;
    const auto resumed = RunTeamWithCrash(g, p, 1, kill_at, 5, path, &replayed);
    EXPECT_GT(replayed, 0u) << "kill at tick " << kill_at;
    ExpectIdenticalEstimates(resumed, reference);
    std::filesystem::remove(path);
  }
}

TEST(DgsJournal, RoundTripsAndCutsATornTail) {
  const std::string path = TempJournalPath("roundtrip");
  SeparatorMessage m;
  m.from_robot = 3;
  m.to_robot = 1;
  m.stage = DgsStage::kPose;
  m.iteration = 17;
  m.initialized = true;
  m.indices = {4, 0x80000002u};
  m.values = {0.5, -1e-300, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 1.0, 2.0, 3.0};
  DgsStatusMessage s;
  s.robot = 2;
  s.stage = DgsStage::kRefine;
  s.round = 9;
  s.converged = true;
  s.change = 1.25e-7;
  s.values = {1.0, 2.0};
  {
    DgsJournal j(path);
    j.Append(m);
    j.Append(s);
    j.Flush();
  }
  // A record cut in the middle, as a process killed while writing leaves it.
  const auto whole = std::filesystem::file_size(path);
  {
    std::ofstream out(path, std::ios::binary | std::ios::app);
    const char partial[] = {1, 100, 0, 0, 0, 7, 7};
    out.write(partial, sizeof(partial));
  }
  {
    DgsJournal j(path);
    const DgsJournalContents& c = j.recovered();
    EXPECT_TRUE(c.torn_tail);
    EXPECT_EQ(c.valid_bytes, whole);
    ASSERT_EQ(c.entries.size(), 2u);
    ASSERT_FALSE(c.entries[0].is_status);
    ASSERT_TRUE(c.entries[1].is_status);
    EXPECT_EQ(c.entries[0].iterate.from_robot, 3u);
    EXPECT_EQ(c.entries[0].iterate.stage, DgsStage::kPose);
    EXPECT_EQ(c.entries[0].iterate.iteration, 17u);
    EXPECT_TRUE(c.entries[0].iterate.initialized);
    EXPECT_FALSE(c.entries[0].iterate.converged);
    EXPECT_EQ(c.entries[0].iterate.indices, m.indices);
    EXPECT_EQ(c.entries[0].iterate.values, m.values);
    EXPECT_EQ(c.entries[1].status.round, 9u);
    EXPECT_TRUE(c.entries[1].status.converged);
    EXPECT_EQ(c.entries[1].status.change, s.change);
    EXPECT_EQ(c.entries[1].status.values, s.values);
    j.Append(s);  // after the cut, not after the garbage
    j.Flush();
  }
  const DgsJournalContents again = DgsJournal::Read(path);
  EXPECT_FALSE(again.torn_tail);
  EXPECT_EQ(again.statuses, 2u);
  EXPECT_EQ(again.entries.back().status.round, 9u);
  std::filesystem::remove(path);
}

TEST(DgsJournal, DamagedFilesNameTheFileAndOffset) {
  const std::string path = TempJournalPath("damaged");
  auto write = [&](const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; };
  auto expect_error = [&](const std::string& what) {
    try {
      DgsJournal::Read(path);
      FAIL() << "accepted: " << what;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  write("not a journal at all");
  expect_error("wrong magic");
  write(std::string("RDVJRNL1") + '\x09' + std::string("\x01\x00\x00\x00\x00", 5));
  expect_error("unknown record kind 9");
  // A record whose index count promises more than the record holds.
  std::string rec("RDVJRNL1");
  rec += '\x01';
  const uint32_t n = 4 + 4 + 1 + 4 + 1 + 4;
  rec.append(reinterpret_cast<const char*>(&n), 4);
  rec.append(std::string(4 + 4, '\0'));
  rec += '\x00';
  rec.append(std::string(4, '\0'));
  rec += '\x00';
  const uint32_t count = 0x40000000u;
  rec.append(reinterpret_cast<const char*>(&count), 4);
  write(rec);
  expect_error("offset 8: indices count runs past the record");
  // A hostile record length is refused, not allocated.
  std::string huge("RDVJRNL1");
  huge += '\x02';
  const uint32_t big = 0xFFFFFFF0u;
  huge.append(reinterpret_cast<const char*>(&big), 4);
  write(huge);
  expect_error("record of");
  write("");
  EXPECT_TRUE(DgsJournal::Read(path).entries.empty());
  std::filesystem::remove(path);
  EXPECT_TRUE(DgsJournal::Read(path).entries.empty());  // missing: nothing
}

}  // namespace
}  // namespace rendezvous::optimizer

// The faulty transport: with 30 % of the datagrams lost, some duplicated, reordered and
// delayed, a reliable reader still gets every sample exactly once and in order, and the
// counts say the faults happened; a namespace host address this namespace lacks is refused.
// Domains 164..167. Run inside `unshare -n` (loopback only).
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/params.h"

namespace rendezvous::dds {
namespace {

using msg::dds_::ObjectMapUpdate_;
using msg::dds_::ObjectMapUpdate_PubSubType;
using testing::HasSubstr;

const std::string kQosFile = RENDEZVOUS_SOURCE_DIR "/../../bringup/qos/rendezvous_qos.xml";

ParticipantOptions Faulty(uint32_t domain, const std::string& name, const WireFaults& f) {
  ParticipantOptions o;
  o.domain_id = domain;
  o.qos_file = kQosFile;
  o.name = name;
  o.wire_faults = f;  // the default profile has SHM: the faults must take it out
  return o;
}

TEST(WireFaults, ParsesAndNamesBadFields) {
  const WireFaults f = WireFaults::FromParams(
      ParamNode::Parse("{loss: 0.3, duplicate: 0.1, reorder: 0.2, delay_ms: 2, seed: 7}"));
  EXPECT_DOUBLE_EQ(f.loss, 0.3);
  EXPECT_DOUBLE_EQ(f.duplicate, 0.1);
  EXPECT_DOUBLE_EQ(f.reorder, 0.2);
  EXPECT_EQ(f.delay_ms, 2u);
  EXPECT_EQ(f.seed, 7u);
  EXPECT_TRUE(f.Any());
  EXPECT_FALSE(WireFaults::FromParams(ParamNode()).Any());
  const WireFaults again = WireFaults::FromParams(ParamNode::Parse(f.ToYaml()));
  EXPECT_DOUBLE_EQ(again.loss, f.loss);
  EXPECT_EQ(again.delay_ms, f.delay_ms);
  for (const auto& [text, field] :
       std::vector<std::pair<std::string, std::string>>{{"{loss: 0.95}", "loss"},
                                                        {"{duplicate: -1}", "duplicate"},
                                                        {"{reorder: 2}", "reorder"},
                                                        {"{delay_ms: -3}", "delay_ms"},
                                                        {"{lose: 0.1}", "lose"}}) {
    try {
      WireFaults::FromParams(ParamNode::Parse(text, "f.yaml"));
      FAIL() << "accepted " << text;
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr(field)) << text;
    }
  }
}

TEST(WireFaults, ReliableReaderGetsEverySampleOnceInOrder) {
  // Separate participants of one process would otherwise hand samples over in memory.
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  WireFaults f;
  f.loss = 0.3;
  f.duplicate = 0.1;
  f.reorder = 0.2;
  f.delay_ms = 1;
  f.seed = 3;
  Participant a(Faulty(164, "faulty_a", f)), b(Faulty(164, "faulty_b", f));
  std::mutex mutex;
  std::vector<uint64_t> stamps;
  Writer<ObjectMapUpdate_PubSubType> w(a, kObjectMapTopic);
  Reader<ObjectMapUpdate_PubSubType> r(b, kObjectMapTopic, [&](const ObjectMapUpdate_& s) {
    std::lock_guard<std::mutex> lock(mutex);
    stamps.push_back(s.stamp_ns());
  });
  ASSERT_TRUE(w.WaitForReaders(1, std::chrono::seconds(30)));
  constexpr int kSamples = 120;
  for (int i = 0; i < kSamples; ++i) {
    ObjectMapUpdate_ s;
    s.robot_id(1);
    s.stamp_ns(static_cast<uint64_t>(i));
    // Every tenth sample spans several datagrams (about 45 kB).
    s.objects(std::vector<msg::dds_::MapObject_>(i % 10 == 0 ? 200 : 3));
    ASSERT_TRUE(w.Write(s));
    // Within the writer's history (KEEP_LAST 16), so nothing is replaced before it is acked.
    if (i % 8 == 7) ASSERT_TRUE(w.WaitForAcknowledgments(std::chrono::seconds(60)));
  }
  ASSERT_TRUE(w.WaitForAcknowledgments(std::chrono::seconds(60)));
  std::vector<uint64_t> want(kSamples);
  for (int i = 0; i < kSamples; ++i) want[i] = static_cast<uint64_t>(i);
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(stamps, want);
  }
  const WireFaultCounts c = a.wire_fault_counts();
  EXPECT_GT(c.datagrams, 200u);
  // 30 % of the datagrams lost, within a wide binomial margin.
  EXPECT_GT(c.dropped, c.datagrams / 5);
  EXPECT_LT(c.dropped, c.datagrams * 2 / 5);
  EXPECT_GT(c.duplicated, 0u);
  EXPECT_GT(c.reordered, 0u);
  EXPECT_EQ(c.delayed, c.datagrams);
  EXPECT_GT(b.wire_fault_counts().dropped, 0u);  // acknacks are lost too
}

TEST(WireFaults, NoFaultsCountNothing) {
  ParticipantOptions o;
  o.domain_id = 166;
  o.qos_file = kQosFile;
  Participant p(o);
  EXPECT_EQ(p.wire_fault_counts().datagrams, 0u);
}

TEST(WireFaults, RefusesBadOptions) {
  ParticipantOptions o;
  o.domain_id = 167;
  o.qos_file = kQosFile;
  o.wire_faults.loss = 0.95;
  try {
    Participant p(o);
    FAIL() << "accepted 95 % loss";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("wire_faults"));
    EXPECT_THAT(e.what(), HasSubstr("loss"));
  }
}

TEST(HostAddress, RefusesAnAddressThisNamespaceDoesNotHave) {
  // The test namespace has loopback only: no link holds 10.231.0.1, and 127.0.0.1 is no link.
  for (const std::string& address : {"10.231.0.1", "127.0.0.1"}) {
    ParticipantOptions o;
    o.domain_id = 165;
    o.qos_file = kQosFile;
    o.host_address = address;
    o.host_peers = {"10.231.0.2"};
    try {
      Participant p(o);
      FAIL() << "accepted host_address " << address;
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr("host_address")) << e.what();
    }
  }
}

}  // namespace
}  // namespace rendezvous::dds

// The counting transport: participants with count_wire_bytes count real datagrams (RTPS
// headers, discovery, heartbeats, acknacks), at least the payload they carry, per destination.
// Domains 160..169. Run inside `unshare -n` (loopback only).
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::dds {
namespace {

using msg::dds_::ObjectMapUpdate_;
using msg::dds_::ObjectMapUpdate_PubSubType;
using testing::HasSubstr;

const std::string kQosFile = RENDEZVOUS_SOURCE_DIR "/../../bringup/qos/rendezvous_qos.xml";

ParticipantOptions Counted(uint32_t domain, const std::string& name) {
  ParticipantOptions o;
  o.domain_id = domain;
  o.qos_file = kQosFile;
  o.name = name;
  o.profile = kLocalhostUdpParticipantProfile;
  o.count_wire_bytes = true;
  return o;
}

TEST(WireCount, RefusesAProfileWithSharedMemory) {
  ParticipantOptions o = Counted(160, "shm");
  o.profile = kLocalhostParticipantProfile;
  try {
    Participant p(o);
    FAIL() << "counted a participant with SHM";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("userTransports"));
    EXPECT_THAT(e.what(), HasSubstr("SHM"));
  }
}

TEST(WireCount, UncountedParticipantSaysSo) {
  ParticipantOptions o;
  o.domain_id = 161;
  o.qos_file = kQosFile;
  Participant p(o);
  EXPECT_FALSE(p.wire_traffic().counted);
}

TEST(WireCount, CountsAtLeastThePayloadPerDestination) {
  // Two participants of one process would otherwise hand samples over in memory; the radios
  // are separate processes.
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  Participant a(Counted(162, "wire_a")), b(Counted(162, "wire_b"));
  std::atomic<int> received{0};
  Writer<ObjectMapUpdate_PubSubType> w(a, kObjectMapTopic);
  Reader<ObjectMapUpdate_PubSubType> r(b, kObjectMapTopic,
                                       [&](const ObjectMapUpdate_&) { ++received; });
  ASSERT_TRUE(w.WaitForReaders(1, std::chrono::seconds(10)));
  const WireTraffic before = a.wire_traffic();
  constexpr int kSamples = 50;
  for (int i = 0; i < kSamples; ++i) {
    ObjectMapUpdate_ s;
    s.robot_id(1);
    s.objects(std::vector<msg::dds_::MapObject_>(3));  // ~0.7 kB of payload each
    ASSERT_TRUE(w.Write(s));
    ASSERT_TRUE(w.WaitForAcknowledgments(std::chrono::seconds(10)));
  }
  EXPECT_EQ(received.load(), kSamples);
  const WireTraffic wa = a.wire_traffic(), wb = b.wire_traffic();
  ASSERT_TRUE(wa.counted);
  EXPECT_GT(wa.sent_datagrams, before.sent_datagrams);
  EXPECT_GE(wa.sent_bytes - before.sent_bytes, w.bytes_sent());
  EXPECT_GT(wb.received_bytes, w.bytes_sent());
  EXPECT_GT(wb.sent_bytes, 0u);  // acknacks and discovery
  // What a sent to b's locators, named by discovery.
  uint64_t to_b = 0;
  for (const auto& d : wa.destinations) {
    EXPECT_EQ(d.address, "127.0.0.1");
    if (d.participant == "wire_b") to_b += d.bytes;
  }
  EXPECT_GE(to_b, w.bytes_sent());
  EXPECT_LE(to_b, wa.sent_bytes);
}

}  // namespace
}  // namespace rendezvous::dds

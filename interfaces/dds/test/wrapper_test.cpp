// Tests of the DDS wrapper in one process: error paths name the file / profile / field, the
// localhost-only rule is enforced, profiles and topics are found and shared. Domains 140..159.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rendezvous/msg/camera_infoPubSubTypes.h>
#include <rendezvous/msg/condensedPubSubTypes.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>
#include <rendezvous/msg/solverPubSubTypes.h>
#include <rendezvous/msg/statusPubSubTypes.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::dds {
namespace {

using msg::dds_::DgsIterate_;
using msg::dds_::DgsIterate_PubSubType;
using testing::HasSubstr;

const std::string kQosFile = RENDEZVOUS_SOURCE_DIR "/../../bringup/qos/rendezvous_qos.xml";

ParticipantOptions Options(uint32_t domain) {
  ParticipantOptions options;
  options.domain_id = domain;
  options.qos_file = kQosFile;
  return options;
}

// Writes a QoS file whose participant profile `name` has the given <rtps> body. Fast DDS keeps
// every loaded profile and transport id in one process-wide registry, so each file uses its
// own names.
std::string WriteProfile(const std::string& name, const std::string& udp_extra,
                         const std::string& rtps_body) {
  const std::string path = testing::TempDir() + "/" + name + ".xml";
  std::ofstream out(path);
  out << R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <transport_descriptors>
    <transport_descriptor><transport_id>)"
      << name << R"(_shm</transport_id><type>SHM</type></transport_descriptor>
    <transport_descriptor><transport_id>)"
      << name << R"(_udp</transport_id><type>UDPv4</type>)" << udp_extra
      << R"(</transport_descriptor>
  </transport_descriptors>
  <participant profile_name=")"
      << name << R"("><rtps>)" << rtps_body << R"(</rtps></participant>
</profiles></dds>
)";
  return path;
}

const std::string kWhitelist =
    "<interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>";
const std::string kLocalBuiltin = R"(<builtin>
  <metatrafficUnicastLocatorList><locator><udpv4><address>127.0.0.1</address></udpv4></locator>
  </metatrafficUnicastLocatorList>
  <initialPeersList><locator><udpv4><address>127.0.0.1</address></udpv4></locator>
  </initialPeersList></builtin>)";

std::string Transports(const std::string& name) {
  return "<userTransports><transport_id>" + name + "_shm</transport_id><transport_id>" + name +
         "_udp</transport_id></userTransports>";
}

template <class Exception>
std::string MessageOf(const ParticipantOptions& options) {
  try {
    Participant participant(options);
  } catch (const Exception& error) {
    return error.what();
  }
  return "no exception";
}

std::string RejectionOf(const std::string& name, const std::string& udp_extra,
                        const std::string& rtps_body) {
  ParticipantOptions options = Options(140);
  options.qos_file = WriteProfile(name, udp_extra, rtps_body);
  options.profile = name;
  return MessageOf<ConfigError>(options);
}

DgsIterate_ Sample(uint32_t iteration, size_t separators) {
  DgsIterate_ sample;
  sample.robot_id(3);
  sample.to_robot(4);
  sample.stage(1);
  sample.iteration(iteration);
  sample.initialized(true);
  for (size_t j = 0; j < separators; ++j) {
    sample.indices().push_back(static_cast<uint32_t>(j * 7));
    for (int v = 0; v < 6; ++v) sample.values().push_back(0.1 * iteration + j + v / 3.0);
  }
  return sample;
}

TEST(ParticipantOptions, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(ParticipantOptions().IsValid(&why)) << why;
  EXPECT_TRUE(WriterOptions().IsValid(&why)) << why;
}

TEST(ParticipantOptions, RejectsDomainWhosePortsDoNotFit) {
  ParticipantOptions options;
  options.domain_id = 233;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("domain_id 233"));
}

TEST(ParticipantOptions, RejectsFlowControllerWithoutLimit) {
  ParticipantOptions options;
  options.flow_controllers.push_back({"radio", 0, 100});
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("flow_controllers[0].max_bytes_per_period"));
}

// Found by fuzzing (test/fuzz/regressions/idl): Fast CDR's BadParamException (a boolean byte
// other than 0 or 1, an unknown encapsulation kind) escaped the generated deserialize.
TEST(TypeSupport, RefusesPayloadsFastCdrRejectsWithoutThrowing) {
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(
      detail::MakeType<msg::dds_::Status_PubSubType>());
  msg::dds_::Status_ sent;
  sent.robot_id(3);
  sent.state("mapping");
  sent.converged(true);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type->m_typeSize);
  ASSERT_TRUE(type->serialize(&sent, &payload));
  const uint32_t bool_at = payload.length - 1;  // `converged` is the last field
  ASSERT_EQ(payload.data[bool_at], 1);
  msg::dds_::Status_ got;
  EXPECT_TRUE(type->deserialize(&payload, &got));
  EXPECT_EQ(got.state(), "mapping");

  payload.data[bool_at] = 2;
  EXPECT_FALSE(type->deserialize(&payload, &got));
  payload.data[bool_at] = 1;
  payload.data[1] = 7;  // encapsulation kind
  EXPECT_FALSE(type->deserialize(&payload, &got));
  payload.data[1] = 1;
  payload.length = bool_at;  // truncated
  EXPECT_FALSE(type->deserialize(&payload, &got));
}

TEST(Participant, MissingQosFileNamesTheFile) {
  ParticipantOptions options = Options(140);
  options.qos_file = "/nonexistent/rendezvous/missing_qos.xml";
  EXPECT_THAT(MessageOf<IoError>(options), HasSubstr("/nonexistent/rendezvous/missing_qos.xml"));
}

TEST(Participant, EnvironmentVariableChoosesTheQosFile) {
  ASSERT_EQ(setenv(kQosFileEnv, "/nonexistent/from_env_qos.xml", 1), 0);
  EXPECT_EQ(QosFilePath(), "/nonexistent/from_env_qos.xml");
  std::string message;
  try {
    Participant participant(141);
  } catch (const IoError& error) {
    message = error.what();
  }
  unsetenv(kQosFileEnv);
  EXPECT_THAT(message, HasSubstr("/nonexistent/from_env_qos.xml"));
  EXPECT_THAT(message, HasSubstr(kQosFileEnv));
}

TEST(Participant, MissingProfileNamesProfileAndFile) {
  ParticipantOptions options = Options(140);
  options.profile = "no_such_profile";
  const std::string message = MessageOf<ConfigError>(options);
  EXPECT_THAT(message, HasSubstr("no_such_profile"));
  EXPECT_THAT(message, HasSubstr("rendezvous_qos.xml"));
}

TEST(Participant, RejectsXmlFastDds29CannotParse) {
  // <flow_controller_descriptor_list> only exists from Fast DDS 2.14.2 / 3.0 on.
  ParticipantOptions options = Options(140);
  options.profile = "newer_syntax";
  options.qos_file = WriteProfile(
      "newer_syntax", kWhitelist,
      kLocalBuiltin + Transports("newer_syntax") +
          "<useBuiltinTransports>false</useBuiltinTransports><flow_controller_descriptor_list>"
          "<flow_controller_descriptor><name>radio</name><max_bytes_per_period>1000"
          "</max_bytes_per_period></flow_controller_descriptor></flow_controller_descriptor_list>");
  const std::string message = MessageOf<ConfigError>(options);
  EXPECT_THAT(message, HasSubstr(options.qos_file));
  EXPECT_THAT(message, HasSubstr("rejected"));
}

TEST(Participant, RejectsBuiltinTransports) {
  EXPECT_THAT(RejectionOf("builtin_on", kWhitelist,
                          kLocalBuiltin + Transports("builtin_on") +
                              "<useBuiltinTransports>true</useBuiltinTransports>"),
              HasSubstr("useBuiltinTransports"));
}

TEST(Participant, RejectsUdpWithoutWhitelist) {
  EXPECT_THAT(RejectionOf("no_whitelist", "",
                          kLocalBuiltin + Transports("no_whitelist") +
                              "<useBuiltinTransports>false</useBuiltinTransports>"),
              HasSubstr("interfaceWhiteList"));
}

TEST(Participant, RejectsWhitelistBeyondLoopback) {
  EXPECT_THAT(
      RejectionOf("wide_whitelist",
                  "<interfaceWhiteList><address>192.168.1.20</address></interfaceWhiteList>",
                  kLocalBuiltin + Transports("wide_whitelist") +
                      "<useBuiltinTransports>false</useBuiltinTransports>"),
      HasSubstr("192.168.1.20"));
}

TEST(Participant, RejectsMulticastDiscovery) {
  const std::string builtin = R"(<builtin>
    <metatrafficUnicastLocatorList><locator><udpv4><address>127.0.0.1</address></udpv4></locator>
    </metatrafficUnicastLocatorList>
    <metatrafficMulticastLocatorList><locator><udpv4><address>239.255.0.1</address></udpv4>
    </locator></metatrafficMulticastLocatorList>
    <initialPeersList><locator><udpv4><address>127.0.0.1</address></udpv4></locator>
    </initialPeersList></builtin>)";
  EXPECT_THAT(RejectionOf("multicast", kWhitelist,
                          builtin + Transports("multicast") +
                              "<useBuiltinTransports>false</useBuiltinTransports>"),
              HasSubstr("metatrafficMulticastLocatorList"));
}

TEST(Participant, RejectsMissingUnicastDiscoveryLocators) {
  EXPECT_THAT(RejectionOf("default_discovery", kWhitelist,
                          Transports("default_discovery") +
                              "<useBuiltinTransports>false</useBuiltinTransports>"),
              HasSubstr("metatrafficUnicastLocatorList"));
}

TEST(Participant, RejectsInitialPeerBeyondLoopback) {
  const std::string builtin = R"(<builtin>
    <metatrafficUnicastLocatorList><locator><udpv4><address>127.0.0.1</address></udpv4></locator>
    </metatrafficUnicastLocatorList>
    <initialPeersList><locator><udpv4><address>10.1.2.3</address></udpv4></locator>
    </initialPeersList></builtin>)";
  EXPECT_THAT(RejectionOf("remote_peer", kWhitelist,
                          builtin + Transports("remote_peer") +
                              "<useBuiltinTransports>false</useBuiltinTransports>"),
              HasSubstr("initialPeersList"));
}

TEST(Participant, CreatesOnTheLocalhostProfile) {
  Participant participant(Options(142));
  EXPECT_EQ(participant.domain_id(), 142u);
  EXPECT_EQ(participant.qos_file(), kQosFile);
  EXPECT_EQ(participant.topic_count(), 0u);
}

TEST(Endpoints, ProfileFollowsTheTopicNameWithDefaultFallback) {
  Participant participant(Options(143));
  Writer<DgsIterate_PubSubType> dgs(participant, kDgsIterateTopic);
  Writer<DgsIterate_PubSubType> other(participant, "rt/rendezvous/test_unlisted");
  Reader<DgsIterate_PubSubType> reader(participant, kDgsIterateTopic);
  EXPECT_EQ(dgs.profile(), kDgsIterateTopic);
  EXPECT_EQ(other.profile(), kDefaultWriterProfile);
  EXPECT_EQ(reader.profile(), kDgsIterateTopic);
}

TEST(Endpoints, MissingNamedProfileThrows) {
  Participant participant(Options(144));
  WriterOptions options;
  options.profile = "no_such_writer_profile";
  try {
    Writer<DgsIterate_PubSubType> writer(participant, kDgsIterateTopic, options);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr("no_such_writer_profile"));
  }
  EXPECT_EQ(participant.topic_count(), 0u);  // the failed writer released its topic
}

TEST(Endpoints, OneTopicPerNameSharedByWritersAndReaders) {
  Participant participant(Options(145));
  {
    Writer<DgsIterate_PubSubType> writer(participant, kDgsIterateTopic);
    Reader<DgsIterate_PubSubType> reader(participant, kDgsIterateTopic);
    Writer<DgsIterate_PubSubType> second(participant, kDgsIterateTopic);
    EXPECT_EQ(participant.topic_count(), 1u);
  }
  EXPECT_EQ(participant.topic_count(), 0u);
}

TEST(Endpoints, TopicWithAnotherTypeThrows) {
  Participant participant(Options(146));
  Writer<DgsIterate_PubSubType> writer(participant, "rt/rendezvous/test_typed");
  try {
    Writer<msg::dds_::Status_PubSubType> status(participant, "rt/rendezvous/test_typed");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr("rendezvous::msg::dds_::DgsIterate_"));
    EXPECT_THAT(error.what(), HasSubstr("rendezvous::msg::dds_::Status_"));
  }
}

TEST(Endpoints, CallbackReceivesEverySampleAndWriterCountsBytes) {
  Participant participant(Options(147));
  std::mutex mutex;
  std::vector<DgsIterate_> received;
  Reader<DgsIterate_PubSubType> reader(participant, kDgsIterateTopic,
                                       [&](const DgsIterate_& sample) {
                                         std::lock_guard<std::mutex> lock(mutex);
                                         received.push_back(sample);
                                       });
  Writer<DgsIterate_PubSubType> writer(participant, kDgsIterateTopic);
  ASSERT_TRUE(writer.WaitForReaders(1, std::chrono::seconds(5)));
  DgsIterate_PubSubType type;
  uint64_t bytes = 0;
  for (uint32_t i = 0; i < 5; ++i) {
    DgsIterate_ sample = Sample(i, 4 + i);
    bytes += type.getSerializedSizeProvider(&sample)();
    ASSERT_TRUE(writer.Write(sample));
  }
  EXPECT_EQ(writer.messages_sent(), 5u);
  EXPECT_EQ(writer.bytes_sent(), bytes);
  for (int wait = 0; wait < 500; ++wait) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (received.size() >= 5) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(received.size(), 5u);
  for (uint32_t i = 0; i < 5; ++i) EXPECT_EQ(received[i], Sample(i, 4 + i));
  EXPECT_EQ(reader.messages_received(), 5u);
}

TEST(Endpoints, TakeWithoutCallback) {
  Participant participant(Options(148));
  Reader<DgsIterate_PubSubType> reader(participant, kDgsIterateTopic);
  Writer<DgsIterate_PubSubType> writer(participant, kDgsIterateTopic);
  EXPECT_FALSE(reader.Take().has_value());
  ASSERT_TRUE(writer.Write(Sample(9, 2)));
  ASSERT_TRUE(reader.WaitForData(std::chrono::seconds(5)));
  const auto sample = reader.Take();
  ASSERT_TRUE(sample.has_value());
  EXPECT_EQ(*sample, Sample(9, 2));
}

TEST(Endpoints, PartitionsSeparateWritersFromReaders) {
  Participant participant(Options(149));
  WriterOptions in_a;
  in_a.partitions = {"robots_a"};
  ReaderOptions in_b;
  in_b.partitions = {"robots_b"};
  ReaderOptions also_a;
  also_a.partitions = {"robots_a"};
  Writer<DgsIterate_PubSubType> writer(participant, kDgsIterateTopic, in_a);
  Reader<DgsIterate_PubSubType> other(participant, kDgsIterateTopic, {}, in_b);
  Reader<DgsIterate_PubSubType> same(participant, kDgsIterateTopic, {}, also_a);
  EXPECT_TRUE(writer.WaitForReaders(1, std::chrono::seconds(5)));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(writer.matched_readers(), 1u);
  EXPECT_EQ(other.matched_writers(), 0u);
  EXPECT_EQ(same.matched_writers(), 1u);
}

TEST(Endpoints, UnknownFlowControllerThrows) {
  Participant participant(Options(150));
  WriterOptions options;
  options.flow_controller = "radio";
  try {
    Writer<DgsIterate_PubSubType> writer(participant, kDgsIterateTopic, options);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr("'radio'"));
  }
}

TEST(Endpoints, NamedFlowControllerWriterIsCreated) {
  ParticipantOptions participant_options = Options(151);
  participant_options.flow_controllers.push_back({"radio", 12500, 100});
  Participant participant(participant_options);
  WriterOptions options;
  options.flow_controller = "radio";
  Writer<DgsIterate_PubSubType> writer(participant, kDgsIterateTopic, options);
  EXPECT_TRUE(writer.Write(Sample(1, 3)));
}

TEST(Endpoints, LegacyByteLimitsInOneParticipantMustAgree) {
  Participant participant(Options(152));
  // The XML radio profiles (condensed graph, object map) use 12500 bytes / 100 ms.
  Writer<msg::dds_::CondensedGraph_PubSubType> graph(participant, kCondensedGraphTopic);
  Writer<msg::dds_::ObjectMapUpdate_PubSubType> map(participant, kObjectMapTopic);
  WriterOptions same;
  same.max_bytes_per_period = 12500;
  same.period_ms = 100;
  Writer<DgsIterate_PubSubType> agreeing(participant, "rt/rendezvous/test_same_limit", same);
  WriterOptions different = same;
  different.max_bytes_per_period = 50000;
  try {
    Writer<DgsIterate_PubSubType> writer(participant, "rt/rendezvous/test_other_limit", different);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr("50000 bytes"));
    EXPECT_THAT(error.what(), HasSubstr("12500 bytes"));
  }
}

TEST(Endpoints, EndpointsMayOutliveTheParticipantObject) {
  auto participant = std::make_unique<Participant>(Options(153));
  Reader<DgsIterate_PubSubType> reader(*participant, kDgsIterateTopic);
  Writer<DgsIterate_PubSubType> writer(*participant, kDgsIterateTopic);
  participant.reset();
  ASSERT_TRUE(writer.Write(Sample(2, 1)));
  ASSERT_TRUE(reader.WaitForData(std::chrono::seconds(5)));
  EXPECT_TRUE(reader.Take().has_value());
}

TEST(Endpoints, CameraInfoReachesAReaderThatJoinsLater) {
  Participant participant(Options(154));
  using msg::dds_::CameraInfo_PubSubType;
  Writer<CameraInfo_PubSubType> writer(participant, kCameraInfoTopic);
  EXPECT_EQ(writer.profile(), kCameraInfoTopic);
  msg::dds_::CameraInfo_ sample;
  sample.robot_id(2);
  sample.width(64);
  ASSERT_TRUE(writer.Write(sample));
  Reader<CameraInfo_PubSubType> late(participant, kCameraInfoTopic);
  EXPECT_EQ(late.profile(), kCameraInfoTopic);
  ASSERT_TRUE(late.WaitForData(std::chrono::seconds(5)));
  const auto received = late.Take();
  ASSERT_TRUE(received.has_value());
  EXPECT_EQ(received->robot_id(), 2u);
  EXPECT_EQ(received->width(), 64u);
}

TEST(SerializedSize, ProviderMatchesTheSerializedPayload) {
  DgsIterate_PubSubType type;
  for (size_t k : {0u, 1u, 10u, 150u}) {
    DgsIterate_ sample = Sample(1, k);
    const uint32_t provider = type.getSerializedSizeProvider(&sample)();
    eprosima::fastrtps::rtps::SerializedPayload_t payload(provider);
    ASSERT_TRUE(type.serialize(&sample, &payload));
    EXPECT_EQ(payload.length, provider) << "k=" << k;
    DgsIterate_ back;
    ASSERT_TRUE(type.deserialize(&payload, &back));
    EXPECT_EQ(back, sample);
  }
}

}  // namespace
}  // namespace rendezvous::dds

// DDS Security on the wrapper's participant: the files' layout, errors that name the file, and
// two participants of one team CA that talk while one of another CA's and one without security
// do not. Certificates
// from bringup/scripts/make_certificates.sh. Domains 176..178. Run inside `unshare -n`.
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rendezvous/msg/object_mapPubSubTypes.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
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

const std::string kSecurityQosFile = RENDEZVOUS_SOURCE_DIR "/../../bringup/qos/rendezvous_qos.xml";
const std::string kCertificateScript =
    RENDEZVOUS_SOURCE_DIR "/../../bringup/scripts/make_certificates.sh";

// A fresh folder per process with the team's (robots 0, 1) and a foreign CA's (robot 0) files.
const std::string& CertificateRoot() {
  static const std::string root = [] {
    const std::string dir = (std::filesystem::temp_directory_path() /
                             ("rendezvous_security_test_" + std::to_string(::getpid())))
                                .string();
    std::filesystem::remove_all(dir);
    const std::string quiet = " > /dev/null";
    EXPECT_EQ(std::system(("bash " + kCertificateScript + " " + dir + "/team 0 1" + quiet).c_str()),
              0);
    EXPECT_EQ(
        std::system(("bash " + kCertificateScript + " " + dir + "/foreign 0" + quiet).c_str()), 0);
    return dir;
  }();
  // Removed when the test process ends.
  static const struct RemoveCertificates {
    std::string dir;
    ~RemoveCertificates() { std::filesystem::remove_all(dir); }
  } remove{root};
  return root;
}

ParticipantOptions Secured(uint32_t domain, const std::string& folder, uint32_t robot) {
  ParticipantOptions o;
  o.domain_id = domain;
  o.qos_file = kSecurityQosFile;
  o.name = "secured" + std::to_string(robot);
  o.security = TeamSecurityFiles(CertificateRoot() + "/" + folder, robot);
  return o;
}

TEST(Security, OffByDefault) {
  EXPECT_FALSE(ParticipantOptions().security.enabled());
  EXPECT_TRUE(TeamSecurityFiles("dir", 3).enabled());
}

TEST(Security, TeamFilesFollowTheScriptsLayout) {
  const SecurityFiles f = TeamSecurityFiles("/x", 3);
  EXPECT_EQ(f.identity_ca, "/x/ca.pem");
  EXPECT_EQ(f.identity_certificate, "/x/robot3/cert.pem");
  EXPECT_EQ(f.private_key, "/x/robot3/key.pem");
  EXPECT_EQ(f.permissions_ca, "/x/ca.pem");
  EXPECT_EQ(f.governance, "/x/governance.p7s");
  EXPECT_EQ(f.permissions, "/x/permissions.p7s");
}

TEST(Security, MissingCertificateIsNamed) {
  ParticipantOptions o = Secured(176, "team", 7);  // no robot7 in the folder
  try {
    Participant p(o);
    FAIL() << "created a participant without its certificate";
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("team/robot7/cert.pem"));
    EXPECT_THAT(e.what(), HasSubstr("security.identity_certificate"));
  }
}

TEST(Security, CertificateOfAnotherCaIsNamed) {
  ParticipantOptions o = Secured(176, "team", 0);
  o.security.identity_certificate = CertificateRoot() + "/foreign/robot0/cert.pem";
  o.security.private_key = CertificateRoot() + "/foreign/robot0/key.pem";
  try {
    Participant p(o);
    FAIL() << "accepted a certificate of another CA";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("foreign/robot0/cert.pem"));
    EXPECT_THAT(e.what(), HasSubstr("does not verify against security.identity_ca"));
  }
}

TEST(Security, TeamMembersTalkAndForeignOrUnsecuredParticipantsDoNot) {
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  Participant a(Secured(177, "team", 0)), b(Secured(177, "team", 1));
  Participant foreign(Secured(177, "foreign", 0));
  ParticipantOptions plain;
  plain.domain_id = 177;
  plain.qos_file = kSecurityQosFile;
  Participant unsecured(plain);
  std::atomic<int> received{0}, foreign_received{0};
  Writer<ObjectMapUpdate_PubSubType> w(a, kObjectMapTopic);
  Reader<ObjectMapUpdate_PubSubType> r(b, kObjectMapTopic,
                                       [&](const ObjectMapUpdate_&) { ++received; });
  Reader<ObjectMapUpdate_PubSubType> spy(foreign, kObjectMapTopic,
                                         [&](const ObjectMapUpdate_&) { ++foreign_received; });
  Writer<ObjectMapUpdate_PubSubType> forged(unsecured, kObjectMapTopic);
  ASSERT_TRUE(w.WaitForReaders(1, std::chrono::seconds(20)));
  ObjectMapUpdate_ s;
  s.robot_id(0);
  ASSERT_TRUE(w.Write(s));
  ASSERT_TRUE(w.WaitForAcknowledgments(std::chrono::seconds(10)));
  for (int i = 0; i < 20 && received.load() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(received.load(), 1);
  // Give the foreign participant the same time the members needed, and more.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_EQ(w.matched_readers(), 1u);
  EXPECT_EQ(r.matched_writers(), 1u);
  EXPECT_EQ(forged.matched_readers(), 0u);
  EXPECT_EQ(spy.matched_writers(), 0u);
  EXPECT_EQ(foreign_received.load(), 0);
}

}  // namespace
}  // namespace rendezvous::dds

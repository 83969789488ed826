// The map_export component over in-process DDS: an ExportRequest_ gets the files written and an
// ExportReply_ naming them; bad params are errors naming the field.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <rendezvous/msg/exportPubSubTypes.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/map_export/map_export_component.h"
#include "rendezvous/objects/catalogue.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous::map_export {
namespace {

class MapExportDdsTest : public TempDirTest {
 protected:
  std::string Catalogue() {
    objects::ObjectCatalogue c;
    objects::CatalogueClass chair;
    chair.name = "chair";
    chair.extent = Eigen::Vector3d(0.5, 0.5, 0.9);
    chair.model_points = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.1f, 0, 0)};
    c.classes.push_back(chair);
    objects::WriteCatalogue(c, Path("catalogue"));
    return Path("catalogue");
  }
};

TEST_F(MapExportDdsTest, UnknownKeyIsAnErrorNamingTheField) {
  const ParamNode n =
      ParamNode::Parse("map_export:\n  catalogue: x\n  resolutoin_m: 0.1\n", "p.yaml")
          .Section("map_export");
  try {
    MapExportParams::FromParams(n);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("resolutoin_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      MapExportParams::FromParams(ParamNode::Parse("map_export: {}\n").Section("map_export")),
      ConfigError);
}

TEST_F(MapExportDdsTest, AnExportRequestWritesTheFilesAndIsAnswered) {
  dds::ParticipantOptions po;
  po.domain_id = 173;
  po.partitions = {"map_export_test_" + std::to_string(::getpid())};
  dds::Participant participant(po);
  ComponentOptions o;
  o.robot_id = 2;
  o.name = "map_export";
  o.participant = &participant;
  o.output_dir = Path("robot2");
  o.params = ParamNode::Parse("catalogue: " + Catalogue() + "\nresolution_m: 0.2\n");
  auto component = ComponentRegistry::Create("map_export", o);

  dds::Writer<msg::dds_::ExportRequest_PubSubType> requests(participant, dds::kExportRequestTopic);
  std::vector<msg::dds_::ExportReply_> replies;
  dds::Reader<msg::dds_::ExportReply_PubSubType> reply_reader(participant, dds::kExportReplyTopic);
  ASSERT_TRUE(requests.WaitForReaders(1, std::chrono::seconds(10)));
  ASSERT_TRUE(reply_reader.WaitForWriters(1, std::chrono::seconds(10)));
  msg::dds_::ExportRequest_ other, mine;
  other.robot_id(5);  // another robot's: ignored
  other.request(1);
  mine.robot_id(2);
  mine.request(42);
  ASSERT_TRUE(requests.Write(other));
  ASSERT_TRUE(requests.Write(mine));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (replies.empty() && std::chrono::steady_clock::now() < deadline) {
    component->Spin();
    for (auto& r : reply_reader.TakeAll()) replies.push_back(r);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].robot_id(), 2u);
  EXPECT_EQ(replies[0].request(), 42u);
  EXPECT_TRUE(replies[0].ok()) << replies[0].message();
  ASSERT_GE(replies[0].files().size(), 4u);
  EXPECT_EQ(replies[0].files()[0], Path("robot2") + "/map.bt");
  for (const auto& f : replies[0].files()) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  octomap::OcTree tree(0.05);
  EXPECT_TRUE(tree.readBinary(Path("robot2/map.bt")));
  EXPECT_NEAR(tree.getResolution(), 0.2, 1e-9);
  EXPECT_NE(component->Status().find("1 exports"), std::string::npos) << component->Status();
}

}  // namespace
}  // namespace rendezvous::map_export

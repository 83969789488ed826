// The map export's IDL readers: good samples round into RobotMap's structs, hostile ones are
// errors naming the sample and the field.
#include "export_conversions.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::map_export {
namespace {

void ExpectError(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    FAIL() << "no error, expected one with '" << part << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(ExportConversions, CloudNeedsThreeFloatsPerPoint) {
  msg::dds_::PointCloud_ c;
  c.keyframe(7);
  c.xyz({1, 2, 3, 4, 5, 6});
  EXPECT_EQ(CloudFromIdl(c).size(), 2u);
  c.xyz({1, 2, 3, 4});
  ExpectError([&] { CloudFromIdl(c); }, "PointCloud_ 7: xyz has 4 floats");
}

TEST(ExportConversions, ObjectListsAreChecked) {
  msg::dds_::ObjectMapUpdate_ m;
  m.robot_id(3);
  msg::dds_::MapObject_ o;
  o.id().robot_id(3);
  o.id().index(9);
  o.class_id(1);
  idl::PutPose(Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 3)), &o.pose());
  o.extent({0.5, 0.5, 0.9});
  idl::PutUpperTriangle(Matrix6::Identity(), &o.covariance());
  m.objects().push_back(o);
  const auto objects = ObjectsFromIdl(m, "ObjectMapUpdate_");
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].id, Key::Object(3, 9));
  EXPECT_EQ(objects[0].class_id, 1u);
  EXPECT_NEAR(objects[0].T_odom_object.t.z(), 3.0, 1e-12);
  m.objects()[0].pose().position()[1] = NAN;
  ExpectError([&] { ObjectsFromIdl(m, "ObjectMapUpdate_"); },
              "ObjectMapUpdate_ from robot 3: objects[0].pose");
  idl::PutPose(Pose3(), &m.objects()[0].pose());
  m.objects()[0].covariance()[0] = -1;
  ExpectError([&] { ObjectsFromIdl(m, "ObjectMapUpdate_"); }, "objects[0].covariance");
}

TEST(ExportConversions, TeamEstimateNeedsATeamAndUnitQuaternions) {
  msg::dds_::TeamEstimate_ e;
  e.robot_id(1);
  e.run(4);
  e.team({0, 1});
  msg::dds_::GraphVariable_ v;
  v.key().robot_id(1);
  v.key().index(2);
  v.key().is_object(true);
  idl::PutPose(Pose3(), &v.estimate());
  e.variables().push_back(v);
  const TeamEstimate t = TeamEstimateFromIdl(e);
  EXPECT_EQ(t.run, 4u);
  EXPECT_EQ(t.T_team_variable.count(Key::Object(1, 2)), 1u);
  e.variables()[0].estimate().quaternion()[3] = 2.0;
  ExpectError([&] { TeamEstimateFromIdl(e); }, "TeamEstimate_ of run 4: variables[0].estimate");
  e.team({});
  ExpectError([&] { TeamEstimateFromIdl(e); }, "team is empty");
}

}  // namespace
}  // namespace rendezvous::map_export

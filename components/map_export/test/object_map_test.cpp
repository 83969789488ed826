// Object map files: JSON round trip, malformed JSON naming the field, PLY boxes, errors.
#include "rendezvous/map_export/object_map.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous::map_export {
namespace {

namespace fs = std::filesystem;

class ObjectMapTest : public TempDirTest {
 protected:
  // Writes the sample map's JSON after `mutate` changed it, reads it back and returns the
  // ParseError's reason ("" when nothing was thrown).
  std::string ReasonAfter(const std::function<void(Json&)>& mutate) {
    Json j = ObjectMapToJson(Sample());
    mutate(j);
    const std::string path = Path("bad.json");
    WriteJsonFile(j, path);
    try {
      ReadObjectMapJson(path);
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), path);
      return e.reason();
    }
    ADD_FAILURE() << "no ParseError";
    return "";
  }

 public:
  static std::vector<MapObject> Sample() {
    std::vector<MapObject> objects(3);
    const char* classes[] = {"chair", "table", "chair"};
    for (int k = 0; k < 3; ++k) {
      MapObject& o = objects[k];
      o.id = Key::Object(static_cast<uint32_t>(k % 2), 10 + k);
      o.class_name = classes[k];
      o.T_world_object =
          se3::Exp((Vector6() << 1.0 + k, -2.0 / 3, 0.25 * k, 0.1, -0.7 * k, 2.9).finished());
      o.extent_m = Eigen::Vector3d(0.5, 0.4 + 0.1 * k, 1.0 / 3);
      const Matrix6 a = Matrix6::Random();
      o.covariance = a * a.transpose() * 1e-3;
      o.observed_by = k == 1 ? std::vector<uint32_t>{1} : std::vector<uint32_t>{0, 1, 3};
    }
    return objects;
  }
};

// objects[i] of a Json built by ObjectMapToJson.
Json& ObjectAt(Json& root, size_t i) { return root["objects"][i]; }

TEST_F(ObjectMapTest, JsonRoundTripKeepsEveryField) {
  const auto objects = Sample();
  const std::string path = Path("objects.json");
  WriteObjectMapJson(objects, path);
  const auto back = ReadObjectMapJson(path);
  ASSERT_EQ(back.size(), objects.size());
  for (size_t k = 0; k < objects.size(); ++k) {
    EXPECT_EQ(back[k].id, objects[k].id);
    EXPECT_EQ(back[k].class_name, objects[k].class_name);
    EXPECT_EQ(back[k].T_world_object.t, objects[k].T_world_object.t);
    EXPECT_LT((back[k].T_world_object.R - objects[k].T_world_object.R).cwiseAbs().maxCoeff(),
              1e-15);
    EXPECT_EQ(back[k].extent_m, objects[k].extent_m);
    EXPECT_EQ(back[k].covariance, objects[k].covariance);
    EXPECT_EQ(back[k].observed_by, objects[k].observed_by);
  }
}

TEST_F(ObjectMapTest, JsonHasTheDocumentedLayout) {
  const Json j = ObjectMapToJson(Sample());
  ASSERT_TRUE(j.contains("format"));
  EXPECT_EQ(j["format"], "rendezvous.object_map");
  EXPECT_EQ(j["version"], kObjectMapJsonVersion);
  const Json& o = j.at("objects").at(1);
  EXPECT_TRUE(o["id"]["robot"].is_number_integer());
  EXPECT_EQ(o["id"]["robot"], 1);
  EXPECT_EQ(o["id"]["index"], 11);
  EXPECT_EQ(o["class"], "table");
  EXPECT_EQ(o["pose"]["position"].size(), 3u);
  EXPECT_EQ(o["pose"]["quaternion_xyzw"].size(), 4u);
  EXPECT_EQ(o["extent"].size(), 3u);
  EXPECT_EQ(o["covariance"].size(), 6u);
  EXPECT_EQ(o["covariance"][5].size(), 6u);
  EXPECT_EQ(o["observed_by"].size(), 1u);
}

TEST_F(ObjectMapTest, EmptyMapRoundTrips) {
  WriteObjectMapJson({}, Path("empty.json"));
  EXPECT_TRUE(ReadObjectMapJson(Path("empty.json")).empty());
}

TEST_F(ObjectMapTest, MissingFieldIsNamed) {
  EXPECT_EQ(ReasonAfter([](Json& j) { ObjectAt(j, 1).erase("extent"); }),
            "objects[1].extent: missing");
}

TEST_F(ObjectMapTest, WrongTypeIsNamed) {
  EXPECT_EQ(ReasonAfter([](Json& j) { ObjectAt(j, 2)["pose"]["position"] = "here"; }),
            "objects[2].pose.position: expected an array of 3 numbers");
  EXPECT_EQ(ReasonAfter([](Json& j) { ObjectAt(j, 0)["class"] = 3; }),
            "objects[0].class: expected a string");
}

TEST_F(ObjectMapTest, BadNumberInsideAnArrayIsNamedWithItsIndex) {
  EXPECT_EQ(ReasonAfter([](Json& j) {
              Json row = Json::array();
              for (int i = 0; i < 6; ++i) row.push_back(i == 4 ? Json("x") : Json(0.0));
              Json cov = Json::array();
              for (int r = 0; r < 6; ++r) cov.push_back(row);
              ObjectAt(j, 0)["covariance"] = std::move(cov);
            }),
            "objects[0].covariance[0][4]: expected a number");
}

TEST_F(ObjectMapTest, NonUnitQuaternionIsNamed) {
  const std::string reason = ReasonAfter([](Json& j) {
    ObjectAt(j, 1)["pose"]["quaternion_xyzw"] = {0.0, 0.0, 0.0, 2.0};
  });
  EXPECT_EQ(reason.rfind("objects[1].pose.quaternion_xyzw: quaternion norm", 0), 0u) << reason;
}

TEST_F(ObjectMapTest, UnknownFieldIsNamed) {
  EXPECT_EQ(ReasonAfter([](Json& j) { ObjectAt(j, 0)["colour"] = "red"; }),
            "objects[0].colour: unknown field");
}

TEST_F(ObjectMapTest, BadIdsAreNamed) {
  EXPECT_EQ(ReasonAfter([](Json& j) { ObjectAt(j, 0)["id"]["robot"] = -1; }),
            "objects[0].id.robot: expected an integer in [0, 4294967295]");
  EXPECT_EQ(ReasonAfter([](Json& j) {
              ObjectAt(j, 2)["id"]["robot"] = 0;
              ObjectAt(j, 2)["id"]["index"] = 10;
            }),
            "objects[2].id: duplicate id o0:10");
  EXPECT_EQ(ReasonAfter([](Json& j) { ObjectAt(j, 0)["observed_by"].push_back(0); }),
            "objects[0].observed_by[3]: robot 0 listed twice");
}

TEST_F(ObjectMapTest, NegativeExtentIsNamed) {
  EXPECT_EQ(ReasonAfter([](Json& j) {
              ObjectAt(j, 0)["extent"] = {0.5, -0.1, 1.0};
            }),
            "objects[0].extent[1]: extent must be >= 0");
}

TEST_F(ObjectMapTest, WrongFormatOrVersionIsNamed) {
  EXPECT_EQ(ReasonAfter([](Json& j) { j["version"] = 2; }),
            "version: unsupported version 2 (expected 1)");
  EXPECT_EQ(ReasonAfter([](Json& j) { j["format"] = "geojson"; }),
            "format: expected \"rendezvous.object_map\"");
}

TEST_F(ObjectMapTest, JsonSyntaxErrorHasItsLine) {
  const std::string path = Path("syntax.json");
  std::ofstream(path) << "{\n  \"format\": \"rendezvous.object_map\",\n  \"version\" 1\n}\n";
  try {
    ReadObjectMapJson(path);
    FAIL() << "no ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 3);
  }
}

TEST_F(ObjectMapTest, WritingNonObjectKeyOrNonFiniteValuesIsRejected) {
  auto objects = Sample();
  objects[0].id = Key::Pose(0, 1);
  EXPECT_THROW(ObjectMapToJson(objects), ValueError);
  objects = Sample();
  objects[1].extent_m.x() = std::nan("");
  EXPECT_THROW(WriteObjectsPly(objects, Path("x.ply")), ValueError);
}

TEST_F(ObjectMapTest, UnwritablePathsThrowIoErrorNamingThem) {
  for (const std::string& path : {Path("no/dir/objects.json"), Path("no/dir/objects.ply")}) {
    try {
      if (path.back() == 'n') {
        WriteObjectMapJson(Sample(), path);
      } else {
        WriteObjectsPly(Sample(), path);
      }
      ADD_FAILURE() << "no IoError for " << path;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadObjectMapJson(Path("absent.json")), IoError);
}

TEST_F(ObjectMapTest, PlyHasHeaderCountsAndOutwardTriangles) {
  const auto objects = Sample();
  const std::string path = Path("objects.ply");
  WriteObjectsPly(objects, path);
  std::ifstream in(path);
  std::vector<std::string> header;
  for (std::string line; std::getline(in, line) && line != "end_header";) header.push_back(line);
  ASSERT_GE(header.size(), 12u);
  EXPECT_EQ(header[0], "ply");
  EXPECT_EQ(header[1], "format ascii 1.0");
  const std::vector<std::string> expected_tail = {
      "element vertex 24",   "property float x",   "property float y",
      "property float z",    "property uchar red", "property uchar green",
      "property uchar blue", "element face 36",    "property list uchar int vertex_indices"};
  const std::vector<std::string> tail(header.end() - static_cast<long>(expected_tail.size()),
                                      header.end());
  EXPECT_EQ(tail, expected_tail);
  const auto chair = ClassColor("chair");
  std::ostringstream chair_comment;
  chair_comment << "comment class chair color " << int{chair[0]} << ' ' << int{chair[1]} << ' '
                << int{chair[2]};
  EXPECT_NE(std::find(header.begin(), header.end(), chair_comment.str()), header.end());

  std::vector<Eigen::Vector3d> vertices;
  for (size_t k = 0; k < objects.size(); ++k) {
    const auto corners = BoxCorners(objects[k]);
    const auto color = ClassColor(objects[k].class_name);
    for (int c = 0; c < 8; ++c) {
      double x, y, z;
      int r, g, b;
      ASSERT_TRUE(in >> x >> y >> z >> r >> g >> b);
      vertices.emplace_back(x, y, z);
      EXPECT_LT((vertices.back() - corners[c]).norm(), 1e-6);
      EXPECT_EQ(r, color[0]);
      EXPECT_EQ(g, color[1]);
      EXPECT_EQ(b, color[2]);
    }
  }
  for (size_t f = 0; f < 36; ++f) {
    int n;
    size_t a, b, c;
    ASSERT_TRUE(in >> n >> a >> b >> c);
    ASSERT_EQ(n, 3);
    const size_t object = f / 12;
    for (size_t v : {a, b, c}) {
      ASSERT_GE(v, 8 * object);
      ASSERT_LT(v, 8 * object + 8);
    }
    const Eigen::Vector3d normal = (vertices[b] - vertices[a]).cross(vertices[c] - vertices[a]);
    const Eigen::Vector3d outward =
        (vertices[a] + vertices[b] + vertices[c]) / 3.0 - objects[object].T_world_object.t;
    EXPECT_GT(normal.dot(outward), 0.0) << "face " << f;
  }
  std::string rest;
  EXPECT_FALSE(in >> rest) << "trailing data: " << rest;
}

TEST(ClassColor, IsStableAndSharedByAClass) {
  EXPECT_EQ(ClassColor("chair"), ClassColor(std::string("chair")));
  // Fixed by the hash and palette: a change here changes every exported map's colours.
  EXPECT_EQ(ClassColor("chair"), (std::array<uint8_t, 3>{255, 225, 25}));
  EXPECT_EQ(ClassColor("table"), (std::array<uint8_t, 3>{0, 130, 200}));
}

TEST(BoxCorners, FollowTheBitPattern) {
  MapObject o;
  o.extent_m = Eigen::Vector3d(2, 4, 6);
  o.T_world_object = Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 1, 1));
  const auto corners = BoxCorners(o);
  EXPECT_EQ(corners[0], Eigen::Vector3d(0, -1, -2));
  EXPECT_EQ(corners[7], Eigen::Vector3d(2, 3, 4));
  EXPECT_EQ(corners[2], Eigen::Vector3d(0, 3, -2));
}

}  // namespace
}  // namespace rendezvous::map_export

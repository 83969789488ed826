// The object catalogue: what the writer writes reads back the same, and every malformed
// catalogue is told its file, line and field.
#include "rendezvous/objects/catalogue.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/objects/point_cloud_io.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous::objects {
namespace {

const char* kAsciiPcd = R"(# .PCD v0.7 - Point Cloud Data file format
VERSION 0.7
FIELDS x y z
SIZE 4 4 4
TYPE F F F
COUNT 1 1 1
WIDTH 3
HEIGHT 1
VIEWPOINT 0 0 0 1 0 0 0
POINTS 3
DATA ascii
0.1 0.2 0.3
-0.1 0 0.25
0 0 -0.5
)";

ObjectCatalogue Sample() {
  ObjectCatalogue c;
  c.classes.push_back({"chair",
                       Eigen::Vector3d(0.5, 0.5, 0.9),
                       1,
                       {Eigen::Vector3f(0.1f, 0.2f, 0.3f), Eigen::Vector3f(-0.25f, 0, 0.45f)}});
  c.classes.push_back(
      {"bin", Eigen::Vector3d(0.35, 0.35, 0.6), 0, {Eigen::Vector3f(0.175f, 0, 0)}});
  c.classes.push_back({"odd \"name\": #1",
                       Eigen::Vector3d(0.1, 0.2, 0.30000000000000004),
                       4,
                       {Eigen::Vector3f(1e-7f, -3.5f, 2.0f)}});
  return c;
}

class CatalogueTest : public TempDirTest {
 protected:
  // catalogue.yaml with one class whose lines are `body` (indented under "  - "), the ascii
  // model at models/m.pcd.
  std::string WriteOne(const std::string& body) {
    Write("models/m.pcd", kAsciiPcd);
    return Write("catalogue.yaml", "classes:\n" + body);
  }
  std::string ErrorOf(const std::string& path) {
    try {
      ReadCatalogue(path);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
};

const char* kGood =
    "  - name: chair\n    extent: [0.5, 0.5, 0.9]\n    yaw_symmetry: 2\n    model: models/m.pcd\n";

TEST_F(CatalogueTest, WrittenCatalogueReadsBackTheSame) {
  WriteCatalogue(Sample(), Path("out"));
  const ObjectCatalogue back = ReadCatalogue(Path("out"));
  const ObjectCatalogue want = Sample();
  ASSERT_EQ(back.classes.size(), want.classes.size());
  for (size_t i = 0; i < want.classes.size(); ++i) {
    EXPECT_EQ(back.classes[i].name, want.classes[i].name);
    EXPECT_EQ(back.classes[i].extent, want.classes[i].extent) << i;  // exact: shortest round trip
    EXPECT_EQ(back.classes[i].yaw_symmetry_order, want.classes[i].yaw_symmetry_order);
    EXPECT_EQ(back.classes[i].model_points, want.classes[i].model_points);
  }
  EXPECT_EQ(back.Find("bin"), 1);
  EXPECT_EQ(back.Find("table"), -1);
  EXPECT_TRUE(std::filesystem::exists(Path("out/models/chair.pcd")));
}

TEST_F(CatalogueTest, ReadsTheYamlPathOrItsFolderAndAsciiModels) {
  const std::string yaml = WriteOne(kGood);
  const ObjectCatalogue a = ReadCatalogue(yaml);
  const ObjectCatalogue b = ReadCatalogue(dir_.string());
  ASSERT_EQ(a.classes.size(), 1u);
  ASSERT_EQ(b.classes.size(), 1u);
  EXPECT_EQ(a.classes[0].yaw_symmetry_order, 2);
  ASSERT_EQ(a.classes[0].model_points.size(), 3u);
  EXPECT_EQ(a.classes[0].model_points[1], Eigen::Vector3f(-0.1f, 0, 0.25f));
  EXPECT_EQ(b.classes[0].model_points, a.classes[0].model_points);
}

TEST_F(CatalogueTest, MalformedClassesNameFileLineAndField) {
  struct Case {
    std::string body;
    std::string where;   // "LINE: field" after the file name
    std::string reason;  // part of the message
  };
  const std::vector<Case> cases = {
      {"  - name: chair\n    yaw_symmetry: 1\n    model: models/m.pcd\n", "2: classes[0].extent",
       "is required"},
      {std::string(kGood) + "    colour: red\n", "6: classes[0].colour", "unknown key"},
      {"  - name: chair\n    extent: [0.5, wide, 0.9]\n    yaw_symmetry: 1\n    model: "
       "models/m.pcd\n",
       "3: classes[0].extent[1]", "wide"},
      {"  - name: chair\n    extent: [0.5, -0.5, 0.9]\n    yaw_symmetry: 1\n    model: "
       "models/m.pcd\n",
       "3: classes[0].extent", "y size must be > 0"},
      {"  - name: chair\n    extent: [0.5, 0.5, 0]\n    yaw_symmetry: 1\n    model: models/m.pcd\n",
       "3: classes[0].extent", "z size must be > 0"},
      {"  - name: chair\n    extent: [0.5, 0.5]\n    yaw_symmetry: 1\n    model: models/m.pcd\n",
       "3: classes[0].extent", "expected [x, y, z]"},
      {"  - name: chair\n    extent: [0.5, 0.5, 0.9]\n    yaw_symmetry: -2\n    model: "
       "models/m.pcd\n",
       "4: classes[0].yaw_symmetry", "must be 0 (continuous)"},
      {"  - name: chair\n    extent: [0.5, 0.5, 0.9]\n    yaw_symmetry: 2.5\n    model: "
       "models/m.pcd\n",
       "4: classes[0].yaw_symmetry", "expected an integer"},
      {"  - name: chair\n    extent: [0.5, 0.5, 0.9]\n    yaw_symmetry: 1\n    model: "
       "models/none.pcd\n",
       "5: classes[0].model", "no such file"},
      {"  - name: chair\n    extent: [0.5, 0.5, 0.9]\n    yaw_symmetry: 1\n    model: /abs/m.pcd\n",
       "5: classes[0].model", "must be relative"},
      {"  - name: \"\"\n    extent: [0.5, 0.5, 0.9]\n    yaw_symmetry: 1\n    model: "
       "models/m.pcd\n",
       "2: classes[0].name", "must not be empty"},
      {std::string(kGood) + kGood, "6: classes[1].name", "repeats 'chair' (classes[0])"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteOne(c.body);
    const std::string message = ErrorOf(path);
    EXPECT_NE(message.find(path + ":" + c.where), std::string::npos)
        << c.where << " -> " << message;
    EXPECT_NE(message.find(c.reason), std::string::npos) << c.reason << " -> " << message;
  }
}

TEST_F(CatalogueTest, NonFiniteModelPointIsNamed) {
  std::string pcd = kAsciiPcd;
  pcd.replace(pcd.find("-0.1 0 0.25"), 11, "-0.1 nan 0.25");
  const std::string yaml = WriteOne(kGood);
  Write("models/m.pcd", pcd);
  const std::string message = ErrorOf(yaml);
  EXPECT_NE(message.find(yaml + ":5: classes[0].model"), std::string::npos) << message;
  EXPECT_NE(message.find("point 1 is not finite"), std::string::npos) << message;
}

TEST_F(CatalogueTest, UnreadableModelIsNamed) {
  const std::string yaml = WriteOne(kGood);
  const std::string pcd = Write("models/m.pcd", "this is not a point cloud\n");
  const std::string message = ErrorOf(yaml);
  EXPECT_NE(message.find(yaml + ":5: classes[0].model"), std::string::npos) << message;
  EXPECT_NE(message.find(pcd + ":1: unknown header keyword"), std::string::npos) << message;
}

TEST_F(CatalogueTest, TruncatedOrFieldlessModelsAreNamed) {
  const std::string yaml = WriteOne(kGood);
  WritePcdPoints(Path("models/m.pcd"), std::vector<Eigen::Vector3f>(100, Eigen::Vector3f(1, 2, 3)));
  {  // cut the file inside its compressed data section
    std::ifstream in(Path("models/m.pcd"), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string data_line = "DATA binary_compressed\n";
    ASSERT_NE(text.find(data_line), std::string::npos);
    std::filesystem::resize_file(Path("models/m.pcd"),
                                 text.find(data_line) + data_line.size() + 12);
  }
  std::string message = ErrorOf(yaml);
  EXPECT_NE(message.find(yaml + ":5: classes[0].model"), std::string::npos) << message;
  EXPECT_NE(message.find(Path("models/m.pcd")), std::string::npos) << message;
  std::string pcd = kAsciiPcd;
  pcd.replace(pcd.find("FIELDS x y z"), 12, "FIELDS x y w");
  Write("models/m.pcd", pcd);
  message = ErrorOf(yaml);
  EXPECT_NE(message.find("no 'z' field"), std::string::npos) << message;
}

TEST_F(CatalogueTest, TopLevelIsChecked) {
  EXPECT_NE(ErrorOf(Write("catalogue.yaml", "classes: []\n")).find("must list at least one class"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("catalogue.yaml", "version: 2\n")).find("version: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("catalogue.yaml", "{}\n")).find("classes: is required"),
            std::string::npos);
  EXPECT_THROW(ReadCatalogue(Path("missing")), IoError);
}

TEST_F(CatalogueTest, WriterRefusesInvalidCatalogues) {
  std::string why;
  EXPECT_TRUE(ObjectCatalogue().IsValid(&why)) << why;
  EXPECT_TRUE(Sample().IsValid(&why)) << why;
  const std::vector<std::pair<std::string, std::function<void(ObjectCatalogue*)>>> cases = {
      {"classes[1].name: repeats", [](ObjectCatalogue* c) { c->classes[1].name = "chair"; }},
      {"classes[0].extent", [](ObjectCatalogue* c) { c->classes[0].extent.y() = 0; }},
      {"classes[2].yaw_symmetry",
       [](ObjectCatalogue* c) { c->classes[2].yaw_symmetry_order = -1; }},
      {"classes[1].model: has no points",
       [](ObjectCatalogue* c) { c->classes[1].model_points.clear(); }},
      {"classes[0].model: has a non-finite",
       [](ObjectCatalogue* c) { c->classes[0].model_points[1].x() = NAN; }},
  };
  for (const auto& [field, mutate] : cases) {
    ObjectCatalogue c = Sample();
    mutate(&c);
    EXPECT_FALSE(c.IsValid(&why));
    EXPECT_EQ(why.rfind(field, 0), 0u) << field << " -> " << why;
    try {
      WriteCatalogue(c, Path("bad"));
      ADD_FAILURE() << "expected ConfigError for " << field;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(std::filesystem::exists(Path("bad/catalogue.yaml")));
}

TEST_F(CatalogueTest, PcdPointsRoundTripAndEmptyCloudIsRefused) {
  const std::vector<Eigen::Vector3f> points = {Eigen::Vector3f(1, 2, 3),
                                               Eigen::Vector3f(-0.5f, 1e-3f, 7)};
  WritePcdPoints(Path("p.pcd"), points);
  EXPECT_EQ(ReadAllPcdPoints(Path("p.pcd")), points);
  EXPECT_THROW(WritePcdPoints(Path("e.pcd"), {}), IoError);
}

}  // namespace
}  // namespace rendezvous::objects

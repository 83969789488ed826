// OctomapBuilder: ray casting of posed clouds, the .bt file as OctoMap itself reads it, the
// reference map from Debian's liboctomap-dev, params and errors.
#include "rendezvous/map_export/octomap_builder.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <optional>
#include <random>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/test_support/data.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous::map_export {
namespace {

namespace fs = std::filesystem;

class OctomapBuilderTest : public TempDirTest {};

// An axis-aligned box of the synthetic scene.
struct Box {
  Eigen::Vector3d min, max;
};

// Distance along the unit ray to the first box it enters (slab method).
std::optional<double> Hit(const Box& b, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double inv = 1.0 / dir[i];
    double a = (b.min[i] - origin[i]) * inv, c = (b.max[i] - origin[i]) * inv;
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  if (t0 > t1) return std::nullopt;
  return t0;
}

double Distance(const Box& b, const Eigen::Vector3d& p) {
  return (p.cwiseMax(b.min).cwiseMin(b.max) - p).norm();
}

const double kVoxelDiagonal = 0.05 * std::sqrt(3.0);

// A wall whose face is at x = 2.02 and a box in front of it; faces sit inside voxels, not on
// their boundaries (0.05 m grid), so that the expected voxel of every hit is unambiguous.
const Box kWall{{2.02, -1.5, -0.5}, {2.07, 1.5, 1.5}};
const Box kCrate{{1.07, 0.07, 0.17}, {1.37, 0.37, 0.47}};

// Camera looking along +z of its frame (x right, y down), as a depth camera does.
Pose3 Camera(const Eigen::Vector3d& position, double yaw) {
  Eigen::Matrix3d R_world_camera;
  R_world_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z -> world x, camera x -> world -y
  return Pose3(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_world_camera,
               position);
}

struct Scan {
  std::vector<Eigen::Vector3f> points_camera;  // NaN where the ray hits nothing
  std::vector<Eigen::Vector3d> hits_world;
  size_t misses = 0;
};

// A 80 x 60 depth image of the scene over 70 x 50 degrees.
Scan DepthImage(const Pose3& T_world_camera, const std::vector<Box>& scene) {
  Scan scan;
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  for (int v = 0; v < 60; ++v) {
    for (int u = 0; u < 80; ++u) {
      const Eigen::Vector3d dir_camera = Eigen::Vector3d(std::tan((u - 39.5) / 79.0 * 1.2217),
                                                         std::tan((v - 29.5) / 59.0 * 0.8727), 1.0)
                                             .normalized();
      const Eigen::Vector3d dir = T_world_camera.R * dir_camera;
      std::optional<double> best;
      for (const Box& b : scene) {
        const auto t = Hit(b, T_world_camera.t, dir);
        if (t && (!best || *t < *best)) best = t;
      }
      if (!best) {
        scan.points_camera.push_back(Eigen::Vector3d::Constant(kNan).cast<float>());
        ++scan.misses;
        continue;
      }
      const Eigen::Vector3d p_world = T_world_camera.t + *best * dir;
      scan.hits_world.push_back(p_world);
      scan.points_camera.push_back((T_world_camera.Inverse() * p_world).cast<float>());
    }
  }
  return scan;
}

octomap::OcTree ReadWithOctomap(const std::string& path) {
  octomap::OcTree tree(0.1);
  EXPECT_TRUE(tree.readBinary(path)) << path;
  return tree;
}

bool SameBytes(const std::string& a, const std::string& b) {
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(fa), {}) ==
         std::string(std::istreambuf_iterator<char>(fb), {});
}

enum class Cell { kUnknown, kFree, kOccupied };
Cell CellAt(const octomap::OcTree& tree, const Eigen::Vector3d& p) {
  const octomap::OcTreeNode* n = tree.search(p.x(), p.y(), p.z());
  if (n == nullptr) return Cell::kUnknown;
  return tree.isNodeOccupied(n) ? Cell::kOccupied : Cell::kFree;
}

TEST(OctomapParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(OctomapParams().IsValid(&why)) << why;
}

TEST(OctomapParams, InvalidValuesAreNamed) {
  OctomapParams p;
  p.resolution_m = 0.0;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("resolution_m"), std::string::npos) << why;
  p = OctomapParams();
  p.occupancy_threshold = 0.99;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("occupancy_threshold"), std::string::npos) << why;
  p = OctomapParams();
  p.prob_miss = 0.6;
  EXPECT_THROW(OctomapBuilder{p}, ConfigError);
}

TEST(OctomapParams, FromParamsReadsFieldsAndNamesUnknownOnes) {
  const auto node = ParamNode::Parse("map:\n  resolution_m: 0.1\n  discretize: true\n", "p.yaml");
  const OctomapParams p = OctomapParams::FromParams(node.Section("map"));
  EXPECT_DOUBLE_EQ(p.resolution_m, 0.1);
  EXPECT_TRUE(p.discretize);
  EXPECT_DOUBLE_EQ(p.max_range_m, OctomapParams().max_range_m);
  try {
    OctomapParams::FromParams(
        ParamNode::Parse("map:\n  resolution: 0.1\n", "p.yaml").Section("map"));
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
  }
}

// The main round trip: two posed depth images of a wall and a crate; the .bt read by OctoMap
// has the surfaces occupied, the space in front of them free and the space behind unknown.
TEST_F(OctomapBuilderTest, BtFileHasSurfacesOccupiedAndRaysFree) {
  const std::vector<Box> scene = {kWall, kCrate};
  const std::vector<Pose3> cameras = {Camera({0.0, 0.0, 0.3}, 0.0), Camera({0.1, -0.6, 0.5}, 0.35)};
  OctomapBuilder builder;
  std::vector<Scan> scans;
  size_t misses = 0;
  for (const Pose3& T : cameras) {
    scans.push_back(DepthImage(T, scene));
    builder.InsertCloud(scans.back().points_camera, T);
    misses += scans.back().misses;
  }
  ASSERT_GT(misses, 0u);  // the image reaches past the wall's edges: NaN points are in the input
  const std::string path = Path("map.bt");
  builder.WriteOctomap(path);

  const octomap::OcTree tree = ReadWithOctomap(path);
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.05);
  size_t hits = 0, occupied = 0, crate_hits = 0, midpoints = 0, free_midpoints = 0;
  for (size_t c = 0; c < cameras.size(); ++c) {
    for (const Eigen::Vector3d& p : scans[c].hits_world) {
      ++hits;
      occupied += CellAt(tree, p) == Cell::kOccupied;
      crate_hits += p.x() < 2.0;
      // Halfway along the ray is open air that the ray crossed, unless it shares a voxel with
      // a surface that the other camera saw (rays grazing the crate).
      const Eigen::Vector3d mid = 0.5 * (cameras[c].t + p);
      if (Distance(kCrate, mid) < kVoxelDiagonal) continue;
      ++midpoints;
      free_midpoints += CellAt(tree, mid) == Cell::kFree;
    }
  }
  ASSERT_GT(crate_hits, 100u);
  // A voxel hit by one camera can be grazed by the other camera's rays; all but a few stay
  // occupied.
  EXPECT_GT(static_cast<double>(occupied), 0.99 * hits) << occupied << " of " << hits;
  EXPECT_GT(midpoints, 0.9 * hits);
  EXPECT_EQ(free_midpoints, midpoints);

  EXPECT_EQ(CellAt(tree, {2.04, 0.0, 0.3}), Cell::kOccupied);    // wall, straight ahead
  EXPECT_EQ(CellAt(tree, {1.09, 0.22, 0.32}), Cell::kOccupied);  // crate front face
  EXPECT_EQ(CellAt(tree, {1.0, -0.3, 0.3}), Cell::kFree);        // in front of the wall
  EXPECT_EQ(CellAt(tree, {2.5, 0.0, 0.3}), Cell::kUnknown);      // behind the wall
  EXPECT_EQ(CellAt(tree, {1.22, 0.22, 0.32}), Cell::kUnknown);   // inside the crate
  EXPECT_EQ(CellAt(tree, {-1.0, 0.0, 0.3}), Cell::kUnknown);     // behind the cameras

  // Our own view of the tree agrees with the file.
  EXPECT_EQ(builder.Query({2.04, 0.0, 0.3}), Occupancy::kOccupied);
  EXPECT_EQ(builder.Query({1.0, -0.3, 0.3}), Occupancy::kFree);
  EXPECT_EQ(builder.Query({2.5, 0.0, 0.3}), Occupancy::kUnknown);
  const OctomapStats s = builder.Stats();
  size_t file_occupied = 0, file_free = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    (tree.isNodeOccupied(*it) ? file_occupied : file_free)++;
  }
  EXPECT_EQ(s.occupied_leaves, file_occupied);
  EXPECT_EQ(s.free_leaves, file_free);
  EXPECT_EQ(s.clouds_inserted, 2u);
  EXPECT_EQ(s.points_skipped, misses);
  EXPECT_EQ(s.points_inserted, hits);
  EXPECT_GT(s.memory_bytes, 0u);
  EXPECT_GT(s.free_volume_m3, s.occupied_volume_m3);
  EXPECT_LT(s.min_m.x(), 0.2);
  EXPECT_GT(s.max_m.x(), 2.02);
}

TEST_F(OctomapBuilderTest, RaysBeyondMaxRangeAddOnlyFreeSpace) {
  OctomapParams params;
  params.max_range_m = 3.0;
  OctomapBuilder builder(params);
  builder.InsertCloud(std::vector<Eigen::Vector3d>{{6.02, 0.02, 0.02}, {1.02, 1.02, 0.02}},
                      Pose3());
  EXPECT_EQ(builder.Query({6.02, 0.02, 0.02}), Occupancy::kUnknown);
  EXPECT_EQ(builder.Query({2.02, 0.02, 0.02}), Occupancy::kFree);
  EXPECT_EQ(builder.Query({4.02, 0.02, 0.02}), Occupancy::kUnknown);
  EXPECT_EQ(builder.Query({1.02, 1.02, 0.02}), Occupancy::kOccupied);
}

TEST_F(OctomapBuilderTest, FloatAndDoubleCloudsGiveTheSameMap) {
  const Pose3 T = Camera({0.0, 0.0, 0.3}, 0.2);
  const Scan scan = DepthImage(T, {kWall, kCrate});
  std::vector<Eigen::Vector3d> points_d;
  for (const auto& p : scan.points_camera) points_d.push_back(p.cast<double>());
  OctomapBuilder a, b;
  a.InsertCloud(scan.points_camera, T);
  b.InsertCloud(points_d, T);
  const OctomapStats sa = a.Stats(), sb = b.Stats();
  EXPECT_EQ(sa.occupied_leaves, sb.occupied_leaves);
  EXPECT_EQ(sa.free_leaves, sb.free_leaves);
}

TEST_F(OctomapBuilderTest, ReferenceMapSurvivesReadAndRewrite) {
  RENDEZVOUS_REQUIRE_DATA("octomap/geb079.bt");
  const std::string reference = DataPath("octomap/geb079.bt");
  const octomap::OcTree original = ReadWithOctomap(reference);
  ASSERT_GT(original.getNumLeafNodes(), 0u);

  const OctomapBuilder builder = OctomapBuilder::ReadOctomap(reference);
  const OctomapStats s = builder.Stats();
  EXPECT_EQ(s.occupied_leaves + s.free_leaves, original.getNumLeafNodes());
  EXPECT_DOUBLE_EQ(builder.params().resolution_m, original.getResolution());

  const std::string path = Path("geb079_rewritten.bt");
  builder.WriteOctomap(path);
  const octomap::OcTree back = ReadWithOctomap(path);
  EXPECT_EQ(back.getNumLeafNodes(), original.getNumLeafNodes());
  EXPECT_EQ(back.size(), original.size());
  EXPECT_DOUBLE_EQ(back.getResolution(), original.getResolution());
  size_t occupied_original = 0, occupied_back = 0;
  for (auto it = original.begin_leafs(); it != original.end_leafs(); ++it) {
    occupied_original += original.isNodeOccupied(*it);
  }
  for (auto it = back.begin_leafs(); it != back.end_leafs(); ++it) {
    occupied_back += back.isNodeOccupied(*it);
  }
  EXPECT_EQ(occupied_back, occupied_original);
  EXPECT_EQ(s.occupied_leaves, occupied_original);
  // Same tree, same writer: the rewrite is byte-identical to Debian's reference file.
  EXPECT_TRUE(SameBytes(path, reference));
}

TEST_F(OctomapBuilderTest, UnwritablePathThrowsIoErrorNamingIt) {
  OctomapBuilder builder;
  const std::string path = Path("no/such/dir/map.bt");
  try {
    builder.WriteOctomap(path);
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(OctomapBuilderTest, ReadingMissingOrForeignFilesThrowsTypedErrors) {
  EXPECT_THROW(OctomapBuilder::ReadOctomap(Path("absent.bt")), IoError);
  const std::string text = Path("not_a_tree.bt");
  std::ofstream(text) << "hello\n";
  try {
    OctomapBuilder::ReadOctomap(text);
    FAIL() << "no ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), text);
  }
}

// Not a regular test: `map_export_test --gtest_also_run_disabled_tests
// --gtest_filter=*Timing*` prints the cost of fusing 100 clouds of 3000 points (0.05 m and 0.1 m).
TEST_F(OctomapBuilderTest, DISABLED_TimingHundredCloudsOf3000Points) {
  // A 6 x 6 x 2.5 m room (floor, ceiling, four walls) with a few crates.
  std::vector<Box> room = {
      {{-3.02, -3.02, -0.05}, {3.02, 3.02, 0.0}}, {{-3.02, -3.02, 2.5}, {3.02, 3.02, 2.55}},
      {{-3.07, -3.02, 0.0}, {-3.02, 3.02, 2.5}},  {{3.02, -3.02, 0.0}, {3.07, 3.02, 2.5}},
      {{-3.02, -3.07, 0.0}, {3.02, -3.02, 2.5}},  {{-3.02, 3.02, 0.0}, {3.02, 3.07, 2.5}},
      {{1.0, 1.0, 0.0}, {1.6, 1.5, 0.8}},         {{-2.0, 0.5, 0.0}, {-1.2, 1.1, 1.0}},
      {{0.3, -2.2, 0.0}, {0.9, -1.7, 0.5}}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-2.0, 2.0), yaw(-M_PI, M_PI);
  std::vector<std::pair<Pose3, std::vector<Eigen::Vector3f>>> clouds;
  for (int k = 0; k < 100; ++k) {
    const Pose3 T = Camera({xy(rng), xy(rng), 1.0}, yaw(rng));
    Scan scan = DepthImage(T, room);  // 4800 rays; keep 3000 finite points
    std::vector<Eigen::Vector3f> points;
    for (const auto& p : scan.points_camera) {
      if (p.allFinite() && points.size() < 3000) points.push_back(p);
    }
    clouds.emplace_back(T, std::move(points));
  }
  for (const auto& [resolution, discretize] :
       std::vector<std::pair<double, bool>>{{0.05, false}, {0.05, true}, {0.1, false}}) {
    OctomapParams params;
    params.resolution_m = resolution;
    params.discretize = discretize;
    OctomapBuilder builder(params);
    // CPU time too: wall time on a shared machine measures the neighbours.
    const std::clock_t cpu_start = std::clock();
    const auto start = std::chrono::steady_clock::now();
    for (const auto& [T, points] : clouds) builder.InsertCloud(points, T);
    const double insert_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double insert_cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    const auto write_start = std::chrono::steady_clock::now();
    builder.WriteOctomap(Path("room.bt"));
    const double write_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - write_start).count();
    const OctomapStats s = builder.Stats();
    std::cout << "discretize=" << discretize << ": 100 clouds x " << clouds[0].second.size()
              << " points at " << resolution << " m: insert " << insert_s << " s wall, "
              << insert_cpu_s << " s CPU (" << insert_cpu_s * 10 << " ms/cloud)"
              << ", write " << write_s << " s, " << fs::file_size(Path("room.bt")) << " bytes, "
              << s.occupied_leaves << " occupied / " << s.free_leaves << " free leaves, "
              << s.memory_bytes / 1e6 << " MB\n";
  }
}

}  // namespace
}  // namespace rendezvous::map_export

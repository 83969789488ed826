// rendezvous_bench_discovery: object discovery on mOSD scenes; recall, precision, time, memory.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "rendezvous/discovery/cloud.h"
#include "rendezvous/discovery/discovery.h"
#include "rendezvous/discovery/object_modeler.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/errors.h"
#include "segment_match.h"

namespace {

const char* kAbout =
    R"(Runs object discovery on the mOSD scenes test0, test16, test31 and learn0, matches segments to the
labelled objects (found when IoU >= 0.5 over valid point indices) and prints recall and precision
per scene and overall, the median time of discovery on one 640x480 frame, and the memory of the
segments (point indices) and of 5 mm voxel models against the raw cloud.)";

const char* kScenes[] = {"test/test0.pcd", "test/test16.pcd", "test/test31.pcd",
                         "learn/learn0.pcd"};

}  // namespace

int main(int argc, char** argv) {
  using namespace rendezvous;
  std::string data =
      std::getenv("RENDEZVOUS_DATA") ? std::getenv("RENDEZVOUS_DATA") : "../shared/data";
  int runs = 10;
  double min_recall = 0.9, min_precision = 0.9;
  CLI::App app("", "rendezvous_bench_discovery");
  cli::Describe(&app, "rendezvous_bench_discovery [options]", kAbout,
                "Exit codes: 0 targets met, 1 below target, 2 bad usage or missing data.");
  app.add_option("--data", data, "dataset root (default $RENDEZVOUS_DATA, else ../shared/data)")
      ->option_text("DIR");
  app.add_option("--runs", runs, "timed runs of one frame (default 10)")->option_text("N");
  app.add_option("--min-recall", min_recall, "exit 1 when overall recall < R (default 0.9)")
      ->option_text("R")
      ->check(cli::kFinite);
  app.add_option("--min-precision", min_precision,
                 "exit 1 when overall precision < P (default 0.9)")
      ->option_text("P")
      ->check(cli::kFinite);
  if (const auto code = cli::Parse(app, argc, argv)) return *code;
  runs = std::max(1, runs);
  const discovery::DiscoveryParams params;
  size_t objects = 0, found = 0, segments = 0, matched = 0;
  std::vector<discovery::Cloud> clouds;
  std::printf("%-18s %7s %8s %7s %9s %6s  best IoU per object\n", "scene", "objects", "segments",
              "recall", "precision", "ms");
  for (const char* scene : kScenes) {
    const std::string path = data + "/point_clouds/mosd/" + scene;
    try {
      clouds.push_back(discovery::ReadPcd(path));
    } catch (const Error& e) {
      std::fprintf(stderr, "rendezvous_bench_discovery: %s\n", e.what());
      return 2;
    }
    const discovery::Cloud& cloud = clouds.back();
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = discovery::Discover(cloud, params);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const auto score = eval::MatchSegments(result.segments, eval::MosdObjects(cloud));
    std::printf("%-18s %7zu %8zu %7.3f %9.3f %6.1f ", scene, score.num_objects, score.num_segments,
                score.Recall(), score.Precision(), ms);
    for (double iou : score.best_iou) std::printf(" %.3f", iou);
    std::printf("\n");
    objects += score.num_objects;
    found += score.objects_found;
    segments += score.num_segments;
    matched += score.segments_matched;
  }
  const double recall = objects ? double(found) / objects : 1.0;
  const double precision = segments ? double(matched) / segments : 1.0;
  std::printf("%-18s %7zu %8zu %7.3f %9.3f\n", "overall", objects, segments, recall, precision);

  // Speed: median over runs of one 640x480 frame (test0).
  const discovery::Cloud& frame = clouds.front();
  std::vector<double> ms;
  discovery::DiscoveryResult result;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    result = discovery::Discover(frame, params);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  std::printf(
      "discovery time, %ux%u frame (%zu valid points): median %.1f ms, min %.1f ms, max %.1f ms "
      "over %d runs\n",
      frame.width, frame.height, frame.NumValid(), ms[ms.size() / 2], ms.front(), ms.back(), runs);

  // Memory: the raw cloud as stored (x y z rgba, 16 bytes a point) vs what discovery keeps.
  const size_t raw_bytes = frame.size() * 16;
  size_t index_bytes = 0, model_bytes = 0;
  for (const auto& s : result.segments) {
    index_bytes += s.indices.size() * sizeof(uint32_t) + sizeof(discovery::Segment);
    model_bytes += discovery::VoxelGridFilter(
                       [&] {
                         std::vector<Eigen::Vector3f> pts;
                         for (uint32_t i : s.indices) pts.push_back(frame.points[i]);
                         return pts;
                       }(),
                       0.005)
                       .size() *
                   sizeof(Eigen::Vector3f);
  }
  std::printf(
      "memory: raw cloud %.2f MB; segments as indices %.3f MB (%.1f%%); 5 mm voxel models %.3f MB "
      "(%.2f%%)\n",
      raw_bytes / 1e6, index_bytes / 1e6, 100.0 * index_bytes / raw_bytes, model_bytes / 1e6,
      100.0 * model_bytes / raw_bytes);
  const bool ok = recall >= min_recall && precision >= min_precision;
  std::printf("targets: recall >= %.2f, precision >= %.2f: %s\n", min_recall, min_precision,
              ok ? "met" : "NOT met");
  return ok ? 0 : 1;
}

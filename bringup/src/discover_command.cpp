// rendezvous discover: object discovery in one PCD cloud; writes per-point labels and objects.
#include <cstdio>
#include <iostream>

#include "cli_args.h"
#include "commands.h"
#include "rendezvous/discovery/cloud.h"
#include "rendezvous/discovery/discovery.h"
#include "rendezvous/interfaces/json.h"

namespace rendezvous::cli {
namespace {

const char* kHelp = R"(usage: rendezvous discover INPUT.pcd --labels OUT.pcd [--objects OUT.json] [options]

Discovers objects in one point cloud (Choudhary et al., IROS 2014): the dominant planes are
removed by RANSAC, what stands on them is clustered, stacks are split, clusters of object size are
kept. INPUT.pcd is any PCD file (ascii, binary or binary_compressed; organised or not).

OUT.pcd has INPUT's points in INPUT's order plus a uint32 `label` field: 0 background, k for
object k (1..K, largest first). OUT.json lists the objects: label, num_points, centroid,
bbox_min, bbox_max, extent (metres, sensor frame) and the support planes.

options:
  --labels OUT.pcd           labelled cloud (required)
  --objects OUT.json         object list
  --plane-distance M         RANSAC inlier distance (default 0.01)
  --max-planes N             planes removed at most (default 3)
  --min-plane-fraction F     smallest plane removed, share of valid points (default 0.1)
  --cluster-tolerance M      clustering distance (default 0.015)
  --min-points N             smallest object (default 500)
  --max-points N             largest object (default 200000)
  --min-extent M             smallest object bounding-box side (default 0.03)
  --max-extent M             largest object bounding-box side (default 1.0)
  --no-stack-split           keep stacked objects together
  --quiet                    no summary line
  --help                     this text
Exit codes: 0 success, 2 bad input or usage (the message names the file).
)";

Json Vec(const Eigen::Vector3f& v) {
  Json a = Json::Array();
  for (int i = 0; i < 3; ++i) a.Push(static_cast<double>(v[i]));
  return a;
}

}  // namespace

int DiscoverCommand(int argc, char** argv) {
  try {
    Args args(argc, argv, 2,
              {"--labels", "--objects", "--plane-distance", "--max-planes", "--min-plane-fraction",
               "--cluster-tolerance", "--min-points", "--max-points", "--min-extent",
               "--max-extent"},
              {"--help", "--quiet", "--no-stack-split"});
    if (args.Has("--help")) {
      std::cout << kHelp;
      return 0;
    }
    if (args.positional().size() != 1) throw UsageError("discover takes exactly one INPUT.pcd");
    if (!args.Has("--labels")) throw UsageError("--labels OUT.pcd is required");
    discovery::DiscoveryParams p;
    p.plane_distance_m = args.GetDouble("--plane-distance", p.plane_distance_m);
    p.max_planes = static_cast<int>(args.GetInt("--max-planes", p.max_planes));
    p.min_plane_fraction = args.GetDouble("--min-plane-fraction", p.min_plane_fraction);
    p.cluster_tolerance_m = args.GetDouble("--cluster-tolerance", p.cluster_tolerance_m);
    const long min_points = args.GetInt("--min-points", static_cast<long>(p.min_points));
    const long max_points = args.GetInt("--max-points", static_cast<long>(p.max_points));
    if (min_points < 1 || max_points < 1) throw UsageError("--min-points and --max-points must be >= 1");
    p.min_points = static_cast<size_t>(min_points);
    p.max_points = static_cast<size_t>(max_points);
    p.min_extent_m = args.GetDouble("--min-extent", p.min_extent_m);
    p.max_extent_m = args.GetDouble("--max-extent", p.max_extent_m);
    p.split_stacks = !args.Has("--no-stack-split");
    std::string why;
    if (!p.IsValid(&why)) throw UsageError(why);

    const std::string input = args.positional()[0];
    const discovery::Cloud cloud = discovery::ReadPcd(input);
    const discovery::DiscoveryResult result = discovery::Discover(cloud, p);
    discovery::WriteLabelledPcd(args.Get("--labels", ""), cloud,
                                discovery::SegmentLabels(result.segments, cloud.size()));
    if (args.Has("--objects")) {
      Json report = Json::Object();
      report["input"] = input;
      report["points"] = cloud.size();
      report["valid_points"] = result.num_valid;
      Json planes = Json::Array();
      for (const auto& plane : result.planes) {
        Json j = Json::Object();
        j["normal"] = Vec(plane.normal);
        j["d"] = static_cast<double>(plane.d);
        j["num_inliers"] = plane.num_inliers;
        planes.Push(j);
      }
      report["planes"] = planes;
      Json objects = Json::Array();
      for (size_t k = 0; k < result.segments.size(); ++k) {
        const auto& s = result.segments[k];
        Json j = Json::Object();
        j["label"] = k + 1;
        j["num_points"] = s.size();
        j["centroid"] = Vec(s.centroid);
        j["bbox_min"] = Vec(s.bbox_min);
        j["bbox_max"] = Vec(s.bbox_max);
        j["extent"] = Vec(s.extent());
        j["support_plane"] = s.support_plane;
        objects.Push(j);
      }
      report["objects"] = objects;
      WriteJsonFile(report, args.Get("--objects", ""));
    }
    if (!args.Has("--quiet")) {
      std::printf("%s: %zu points (%zu valid), %zu planes, %zu objects\n", input.c_str(),
                  cloud.size(), result.num_valid, result.planes.size(), result.segments.size());
    }
    return 0;
  } catch (const Error& e) {
    std::cerr << "rendezvous discover: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous discover: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rendezvous::cli

// rendezvous discover: object discovery in one PCD cloud; writes per-point labels and objects.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.h"
#include "rendezvous/discovery/cloud.h"
#include "rendezvous/discovery/discovery.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"

namespace rendezvous::cli {
namespace {

const char* kDiscoverAbout =
    R"(Discovers objects in one point cloud (Choudhary et al., IROS 2014): the dominant planes are
removed by RANSAC, what stands on them is clustered, stacks are split, clusters of object size are
kept. INPUT.pcd is any PCD file (ascii, binary or binary_compressed; organised or not).

OUT.pcd has INPUT's points in INPUT's order plus a uint32 `label` field: 0 background, k for
object k (1..K, largest first). OUT.json lists the objects: label, num_points, centroid,
bbox_min, bbox_max, extent (metres, sensor frame) and the support planes.)";

struct DiscoverArgs {
  std::string input;
  std::string labels;
  std::string objects;
  discovery::DiscoveryParams params;
  bool no_stack_split = false;
  bool quiet = false;
};

Json Vec(const Eigen::Vector3f& v) {
  Json a = Json::array();
  for (int i = 0; i < 3; ++i) a.push_back(static_cast<double>(v[i]));
  return a;
}

int Discover(const DiscoverArgs& args) {
  try {
    discovery::DiscoveryParams p = args.params;
    p.split_stacks = !args.no_stack_split;
    std::string why;
    if (!p.IsValid(&why)) throw Error(why);

    const std::string& input = args.input;
    const discovery::Cloud cloud = discovery::ReadPcd(input);
    const discovery::DiscoveryResult result = discovery::Discover(cloud, p);
    discovery::WriteLabelledPcd(args.labels, cloud,
                                discovery::SegmentLabels(result.segments, cloud.size()));
    if (!args.objects.empty()) {
      Json report = Json::object();
      report["input"] = input;
      report["points"] = cloud.size();
      report["valid_points"] = result.num_valid;
      Json planes = Json::array();
      for (const auto& plane : result.planes) {
        Json j = Json::object();
        j["normal"] = Vec(plane.normal);
        j["d"] = static_cast<double>(plane.d);
        j["num_inliers"] = plane.num_inliers;
        planes.push_back(std::move(j));
      }
      report["planes"] = std::move(planes);
      Json objects = Json::array();
      for (size_t k = 0; k < result.segments.size(); ++k) {
        const auto& s = result.segments[k];
        Json j = Json::object();
        j["label"] = k + 1;
        j["num_points"] = s.size();
        j["centroid"] = Vec(s.centroid);
        j["bbox_min"] = Vec(s.bbox_min);
        j["bbox_max"] = Vec(s.bbox_max);
        j["extent"] = Vec(s.extent());
        j["support_plane"] = s.support_plane;
        objects.push_back(std::move(j));
      }
      report["objects"] = std::move(objects);
      WriteJsonFile(report, args.objects);
    }
    if (!args.quiet) {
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

}  // namespace

void AddDiscoverCommand(CLI::App* app, CommandRun* run) {
  CLI::App* sub = app->add_subcommand("discover", kDiscoverSummary);
  Describe(sub, "rendezvous discover INPUT.pcd --labels OUT.pcd [--objects OUT.json] [options]",
           kDiscoverAbout,
           "Exit codes: 0 success, 2 bad input or usage (the message names the file).");
  sub->get_formatter()->column_width(29);
  auto a = std::make_shared<DiscoverArgs>();
  discovery::DiscoveryParams& p = a->params;
  sub->add_option("INPUT.pcd", a->input, "the point cloud")->required();
  sub->add_option("--labels", a->labels, "labelled cloud (required)")
      ->option_text("OUT.pcd")
      ->required();
  sub->add_option("--objects", a->objects, "object list")->option_text("OUT.json");
  sub->add_option("--plane-distance", p.plane_distance_m, "RANSAC inlier distance (default 0.01)")
      ->option_text("M")
      ->check(kFinite);
  sub->add_option("--max-planes", p.max_planes, "planes removed at most (default 3)")
      ->option_text("N");
  sub->add_option("--min-plane-fraction", p.min_plane_fraction,
                  "smallest plane removed, share of valid points (default 0.1)")
      ->option_text("F")
      ->check(kFinite);
  sub->add_option("--cluster-tolerance", p.cluster_tolerance_m,
                  "clustering distance (default 0.015)")
      ->option_text("M")
      ->check(kFinite);
  sub->add_option("--min-points", p.min_points, "smallest object (default 500)")
      ->option_text("N")
      ->check(CLI::PositiveNumber);
  sub->add_option("--max-points", p.max_points, "largest object (default 200000)")
      ->option_text("N")
      ->check(CLI::PositiveNumber);
  sub->add_option("--min-extent", p.min_extent_m,
                  "smallest object bounding-box side (default 0.03)")
      ->option_text("M")
      ->check(kFinite);
  sub->add_option("--max-extent", p.max_extent_m, "largest object bounding-box side (default 1.0)")
      ->option_text("M")
      ->check(kFinite);
  sub->add_flag("--no-stack-split", a->no_stack_split, "keep stacked objects together");
  sub->add_flag("--quiet", a->quiet, "no summary line");
  sub->callback([a, run] { *run = [a] { return Discover(*a); }; });
}

}  // namespace rendezvous::cli

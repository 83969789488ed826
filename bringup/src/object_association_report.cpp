// Association accuracy of an object experiment (see object_association_report.h).
#include "object_association_report.h"

#include <cmath>
#include <map>

#include "rendezvous/eval/object_metrics.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::cli {
namespace {

// The true object index (into world.objects) of a recorded detection, or -1 for a false
// positive: the world keyframe's detection of the same class and the same box.
int TrueObjectOf(const simulator::ObjectWorld& world, uint32_t robot, const Json& d,
                 const std::map<int64_t, int>& index_of, const std::string& where) {
  const uint64_t k =
      static_cast<uint64_t>(JsonInteger(JsonField(d, "keyframe", where), where + ".keyframe"));
  const auto& run = world.robots.at(robot);
  if (k >= run.keyframes.size())
    throw ParseError(where, 0, "keyframe " + std::to_string(k) + " is not in the world");
  const int64_t c = JsonInteger(JsonField(d, "class_id", where), where + ".class_id");
  const Json& box = JsonArray(JsonField(d, "box", where), where + ".box", 4);
  double b[4];
  for (int i = 0; i < 4; ++i) b[i] = JsonNumber(box[i], where + ".box[" + std::to_string(i) + "]");
  for (const simulator::Detection& w : run.keyframes[k].detections) {
    if (static_cast<int64_t>(w.class_id) != c) continue;
    const double e = std::abs(w.box.u_min - b[0]) + std::abs(w.box.v_min - b[1]) +
                     std::abs(w.box.u_max - b[2]) + std::abs(w.box.v_max - b[3]);
    if (e > 1e-6) continue;
    if (w.object_id < 0) return -1;
    const auto it = index_of.find(w.object_id);
    return it == index_of.end() ? -1 : it->second;
  }
  throw ParseError(where, 0,
                   "keyframe " + std::to_string(k) +
                       ": no detection of this class and box in the world (another seed?)");
}

Json Share(size_t correct, size_t total) {
  return total > 0 ? Json(static_cast<double>(correct) / static_cast<double>(total))
                   : Json(nullptr);
}

}  // namespace

Json ScoreObjectAssociations(const simulator::ObjectWorld& world, const PoseGraph& graph,
                             const std::vector<Pose3>& estimates,
                             const std::vector<eval::Sim3>& S_world_team, const std::string& out,
                             double gate_m) {
  std::vector<eval::ClassifiedPoint> truth;
  std::map<int64_t, int> index_of;
  for (const auto& o : world.objects) {
    index_of[o.id] = static_cast<int>(truth.size());
    truth.push_back({o.class_id, o.T_world_object.t});
  }
  eval::ObjectMatchParams mp;
  mp.gate_m = gate_m;
  size_t total = 0, correct = 0, unassociated = 0, fp = 0, fp_on = 0;
  size_t measured_total = 0, measured_correct = 0;
  Json per_robot = Json::object();
  for (uint32_t r = 0; r < world.robots.size(); ++r) {
    const std::string file = out + "/robot" + std::to_string(r) + "/associations.json";
    const Json a = ReadJsonFile(file);
    // The robot's confirmed landmarks in the world frame, matched one-to-one to the truth.
    std::vector<eval::ClassifiedPoint> mapped;
    std::map<int64_t, size_t> mapped_of;  // landmark index -> slot in `mapped`
    const Json& lms = JsonArray(JsonField(a, "landmarks", file + ":"), file + ": landmarks");
    for (size_t i = 0; i < lms.size(); ++i) {
      const std::string at = file + ": landmarks[" + std::to_string(i) + "]";
      const int64_t index = JsonInteger(JsonField(lms[i], "index", at), at + ".index");
      const Key key = Key::Object(r, static_cast<uint64_t>(index));
      if (!graph.HasVariable(key)) continue;  // not in the team's graph: matches nothing
      mapped_of[index] = mapped.size();
      mapped.push_back(
          {static_cast<uint32_t>(JsonInteger(JsonField(lms[i], "class_id", at), at + ".class_id")),
           S_world_team.at(r) * estimates.at(graph.IndexOf(key)).t});
    }
    const eval::ObjectMatch match = eval::MatchObjects(mapped, truth, mp);
    const Json& dets = JsonArray(JsonField(a, "detections", file + ":"), file + ": detections");
    size_t robot_total = 0, robot_correct = 0;
    for (size_t i = 0; i < dets.size(); ++i) {
      const std::string at = file + ": detections[" + std::to_string(i) + "]";
      const int t = TrueObjectOf(world, r, dets[i], index_of, at);
      const int64_t l = JsonInteger(JsonField(dets[i], "landmark", at), at + ".landmark", -1);
      const bool measured = JsonBool(JsonField(dets[i], "measured", at), at + ".measured");
      if (t < 0) {
        ++fp;
        fp_on += l >= 0;
        continue;
      }
      const auto it = mapped_of.find(l);
      const bool ok = l >= 0 && it != mapped_of.end() && match.truth_of_mapped[it->second] == t;
      ++robot_total;
      robot_correct += ok;
      unassociated += l < 0;
      if (measured) {
        ++measured_total;
        measured_correct += ok;
      }
    }
    total += robot_total;
    correct += robot_correct;
    per_robot["robot" + std::to_string(r)] = Share(robot_correct, robot_total);
  }
  Json j;
  j["within_robots"] = Share(correct, total);
  j["true_detections"] = total;
  j["correct"] = correct;
  j["unassociated"] = unassociated;
  j["false_positives"] = fp;
  j["false_positives_on_landmarks"] = fp_on;
  Json m;
  m["true_detections"] = measured_total;
  m["correct"] = measured_correct;
  m["within_robots"] = Share(measured_correct, measured_total);
  j["measured"] = std::move(m);
  j["per_robot"] = std::move(per_robot);
  return j;
}

}  // namespace rendezvous::cli

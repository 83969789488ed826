#include "rendezvous/idl/graph_conversions.h"

#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::idl {

namespace {

void PutKey(const Key& k, msg::dds_::GraphKey_* out) {
  out->robot_id(k.robot_id);
  out->index(k.index);
  out->is_object(k.kind == KeyKind::kObject);
}

Key GetKey(const msg::dds_::GraphKey_& k) {
  return k.is_object() ? Key::Object(k.robot_id(), k.index()) : Key::Pose(k.robot_id(), k.index());
}

}  // namespace

msg::dds_::LocalGraph_ ToIdl(const PoseGraph& graph, uint32_t robot, uint32_t version,
                             uint64_t stamp_ns) {
  msg::dds_::LocalGraph_ m;
  m.robot_id(robot);
  m.version(version);
  m.stamp_ns(stamp_ns);
  m.variables().reserve(graph.NumVariables());
  for (size_t i = 0; i < graph.NumVariables(); ++i) {
    msg::dds_::GraphVariable_ v;
    PutKey(graph.KeyAt(i), &v.key());
    PutPose(graph.HasEstimate(i) ? graph.Estimate(i) : Pose3(), &v.estimate());
    m.variables().push_back(v);
  }
  m.factors().reserve(graph.NumFactors());
  for (const auto& f : graph.factors()) {
    msg::dds_::GraphFactor_ c;
    PutKey(f.from, &c.from_key());
    PutKey(f.to, &c.to_key());
    PutPose(f.T_from_to, &c.mean());
    PutUpperTriangle(f.information, &c.information());
    m.factors().push_back(c);
  }
  return m;
}

PoseGraph CheckedGraph(const msg::dds_::LocalGraph_& m) {
  const std::string where = "LocalGraph_ of robot " + std::to_string(m.robot_id());
  if (m.variables().size() > kMaxGraphVariables)
    throw Error(where + ": variables: more than " + std::to_string(kMaxGraphVariables));
  if (m.factors().size() > kMaxGraphFactors)
    throw Error(where + ": factors: more than " + std::to_string(kMaxGraphFactors));
  PoseGraph g;
  for (size_t i = 0; i < m.variables().size(); ++i) {
    const auto& v = m.variables()[i];
    const std::string w = where + ": variables[" + std::to_string(i) + "]";
    const Key k = GetKey(v.key());
    if (g.HasVariable(k)) throw Error(w + ": duplicate variable " + k.ToString());
    g.AddVariable(k, CheckedPose(v.estimate(), w + ".estimate"));
  }
  for (size_t i = 0; i < m.factors().size(); ++i) {
    const auto& c = m.factors()[i];
    const std::string w = where + ": factors[" + std::to_string(i) + "]";
    RelativePoseFactor f;
    f.from = GetKey(c.from_key());
    f.to = GetKey(c.to_key());
    if (!g.HasVariable(f.from) || !g.HasVariable(f.to))
      throw Error(w + ": joins a variable the graph does not have");
    if (f.from == f.to) throw Error(w + ": joins a variable to itself");
    f.T_from_to = CheckedPose(c.mean(), w + ".mean");
    f.information = CheckedUpperTriangle(c.information(), w + ".information", true);
    f.ComputeIsotropicWeights();
    g.AddFactor(f);
  }
  return g;
}

}  // namespace rendezvous::idl

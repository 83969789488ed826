#include "rendezvous/interfaces/params.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous {

struct ParamNode::Impl {
  YAML::Node node;
  std::string source;
  std::string path;
  Impl() = default;
  Impl(const Impl& o) : source(o.source), path(o.path) { node.reset(o.node); }
  Impl& operator=(const Impl& o) {
    node.reset(o.node);
    source = o.source;
    path = o.path;
    return *this;
  }
};

ParamNode::ParamNode() : impl_(std::make_unique<Impl>()) {}
ParamNode::~ParamNode() = default;
ParamNode::ParamNode(const ParamNode& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
ParamNode& ParamNode::operator=(const ParamNode& o) {
  *impl_ = *o.impl_;
  return *this;
}

ParamNode ParamNode::Parse(const std::string& text, const std::string& source) {
  ParamNode p;
  p.impl_->source = source;
  try {
    p.impl_->node.reset(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1), "invalid YAML: " + e.msg);
  }
  if (p.impl_->node && !p.impl_->node.IsNull() && !p.impl_->node.IsMap()) {
    throw ConfigError(source, "the top level must be a map of sections");
  }
  return p;
}

ParamNode ParamNode::LoadFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw IoError("cannot open parameter file " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return Parse(ss.str(), path);
}

const std::string& ParamNode::path() const { return impl_->path; }

std::string ParamNode::Where(const std::string& name) const {
  std::string where = impl_->source;
  // yaml-cpp's Node::operator= writes through to the tree: bind new nodes with reset().
  const bool sub = !name.empty() && impl_->node && impl_->node.IsMap() && impl_->node[name];
  YAML::Node n;
  n.reset(sub ? impl_->node[name] : impl_->node);
  if (n && n.Mark().line >= 0) where += ":" + std::to_string(n.Mark().line + 1);
  std::string field = impl_->path;
  if (!name.empty()) field += (field.empty() ? "" : ".") + name;
  return where + (field.empty() ? "" : ": " + field);
}

bool ParamNode::IsEmpty() const {
  return !impl_->node || impl_->node.IsNull() || impl_->node.size() == 0;
}

bool ParamNode::Has(const std::string& name) const {
  return impl_->node && impl_->node.IsMap() && impl_->node[name];
}

ParamNode ParamNode::Section(const std::string& name) const {
  ParamNode p;
  p.impl_->source = impl_->source;
  p.impl_->path = impl_->path.empty() ? name : impl_->path + "." + name;
  if (!Has(name)) return p;
  YAML::Node n = impl_->node[name];
  if (!n.IsMap() && !n.IsNull()) throw ConfigError(Where(name), "must be a map");
  p.impl_->node.reset(n);
  return p;
}

std::vector<ParamNode> ParamNode::Items(const std::string& name) const {
  std::vector<ParamNode> out;
  if (!Has(name)) return out;
  YAML::Node n = impl_->node[name];
  if (!n.IsSequence()) throw ConfigError(Where(name), "must be a list");
  for (size_t i = 0; i < n.size(); ++i) {
    ParamNode p;
    p.impl_->source = impl_->source;
    p.impl_->path =
        (impl_->path.empty() ? name : impl_->path + "." + name) + "[" + std::to_string(i) + "]";
    p.impl_->node.reset(n[i]);
    out.push_back(p);
  }
  return out;
}

namespace {
template <typename T>
T Convert(const YAML::Node& n, const std::string& where, const char* type) {
  if (!n.IsScalar()) throw ConfigError(where, std::string("expected ") + type);
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where, std::string("expected ") + type + ", got '" + n.Scalar() + "'");
  }
}
}  // namespace

double ParamNode::GetDouble(const std::string& name, double fallback) const {
  if (!Has(name)) return fallback;
  const double v = Convert<double>(impl_->node[name], Where(name), "a number");
  if (!std::isfinite(v)) throw ConfigError(Where(name), "must be finite");
  return v;
}

long ParamNode::GetInt(const std::string& name, long fallback) const {
  if (!Has(name)) return fallback;
  return Convert<long>(impl_->node[name], Where(name), "an integer");
}

bool ParamNode::GetBool(const std::string& name, bool fallback) const {
  if (!Has(name)) return fallback;
  return Convert<bool>(impl_->node[name], Where(name), "true or false");
}

std::string ParamNode::GetString(const std::string& name, const std::string& fallback) const {
  if (!Has(name)) return fallback;
  return Convert<std::string>(impl_->node[name], Where(name), "a string");
}

std::vector<long> ParamNode::GetIntList(const std::string& name,
                                        const std::vector<long>& fallback) const {
  if (!Has(name)) return fallback;
  YAML::Node n = impl_->node[name];
  if (!n.IsSequence()) throw ConfigError(Where(name), "expected a list of integers");
  std::vector<long> out;
  for (size_t i = 0; i < n.size(); ++i) {
    out.push_back(Convert<long>(n[i], Where(name) + "[" + std::to_string(i) + "]", "an integer"));
  }
  return out;
}

std::vector<std::string> ParamNode::GetStringList(const std::string& name,
                                                  const std::vector<std::string>& fallback) const {
  if (!Has(name)) return fallback;
  YAML::Node n = impl_->node[name];
  if (!n.IsSequence()) throw ConfigError(Where(name), "expected a list of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i) {
    out.push_back(
        Convert<std::string>(n[i], Where(name) + "[" + std::to_string(i) + "]", "a string"));
  }
  return out;
}

std::vector<double> ParamNode::GetDoubleList(const std::string& name,
                                             const std::vector<double>& fallback) const {
  if (!Has(name)) return fallback;
  YAML::Node n = impl_->node[name];
  if (!n.IsSequence()) throw ConfigError(Where(name), "expected a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string where = Where(name) + "[" + std::to_string(i) + "]";
    const double v = Convert<double>(n[i], where, "a number");
    if (!std::isfinite(v)) throw ConfigError(where, "must be finite");
    out.push_back(v);
  }
  return out;
}

double ParamNode::RequireDouble(const std::string& name) const {
  if (!Has(name)) throw ConfigError(Where(name), "is required");
  return GetDouble(name, 0.0);
}

long ParamNode::RequireInt(const std::string& name) const {
  if (!Has(name)) throw ConfigError(Where(name), "is required");
  return GetInt(name, 0);
}

std::string ParamNode::RequireString(const std::string& name) const {
  if (!Has(name)) throw ConfigError(Where(name), "is required");
  return GetString(name, "");
}

void ParamNode::RequireOnlyKeys(const std::set<std::string>& known) const {
  if (!impl_->node || !impl_->node.IsMap()) return;
  for (const auto& kv : impl_->node) {
    if (!kv.first.IsScalar()) {  // `{[a]: 1}`: a list or map as a key
      std::string where = impl_->source;
      if (kv.first.Mark().line >= 0) where += ":" + std::to_string(kv.first.Mark().line + 1);
      throw ConfigError(where + (impl_->path.empty() ? "" : ": " + impl_->path),
                        "a key must be a name, not a list or a map");
    }
    const std::string key = kv.first.Scalar();
    if (!known.count(key)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError(Where(key), "unknown key (known: " + list + ")");
    }
  }
}

std::string ParamNode::ToYaml() const {
  if (!impl_->node || impl_->node.IsNull()) return "{}";
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << impl_->node;
  return e.c_str();
}

}  // namespace rendezvous

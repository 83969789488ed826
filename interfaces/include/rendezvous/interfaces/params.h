// Parameters from YAML, sectioned per component. Every read names its field; unknown keys,
// wrong types and malformed files throw ConfigError with "FILE:LINE: section.field: reason".
#pragma once

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace rendezvous {

class ParamNode {
 public:
  ParamNode();  ///< an empty node: every Get returns its default
  ~ParamNode();
  ParamNode(const ParamNode&);
  ParamNode& operator=(const ParamNode&);

  /// Throws IoError when the file is unreadable, ConfigError when it is not valid YAML.
  static ParamNode LoadFile(const std::string& path);
  static ParamNode Parse(const std::string& text, const std::string& source = "<string>");

  /// A sub-map; a missing section is an empty node. Throws when the key holds a non-map.
  ParamNode Section(const std::string& name) const;
  /// Elements of a sequence (empty when absent).
  std::vector<ParamNode> Items(const std::string& name) const;
  bool Has(const std::string& name) const;
  bool IsEmpty() const;

  double GetDouble(const std::string& name, double fallback) const;
  long GetInt(const std::string& name, long fallback) const;
  bool GetBool(const std::string& name, bool fallback) const;
  std::string GetString(const std::string& name, const std::string& fallback) const;
  std::vector<long> GetIntList(const std::string& name, const std::vector<long>& fallback) const;
  std::vector<std::string> GetStringList(const std::string& name,
                                         const std::vector<std::string>& fallback) const;
  /// A list of finite numbers.
  std::vector<double> GetDoubleList(const std::string& name,
                                    const std::vector<double>& fallback) const;
  /// As GetX, but a missing key is an error.
  double RequireDouble(const std::string& name) const;
  long RequireInt(const std::string& name) const;
  std::string RequireString(const std::string& name) const;

  /// Throws ConfigError naming the first key that is not in `known`.
  void RequireOnlyKeys(const std::set<std::string>& known) const;

  /// The node as YAML text in flow style on one line ("{}" when empty), e.g. to pass a section
  /// on to a component's params file.
  std::string ToYaml() const;
  /// "section.sub" of this node, for messages.
  const std::string& path() const;
  /// "FILE:LINE: path.name" for messages about field `name` (or this node).
  std::string Where(const std::string& name = "") const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous

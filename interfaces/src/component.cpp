#include "rendezvous/interfaces/component.h"

#include <map>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous {
namespace {
std::map<std::string, ComponentFactory>& Table() {
  static std::map<std::string, ComponentFactory> table;  // filled during static initialisation
  return table;
}
}  // namespace

bool ComponentRegistry::Register(const std::string& name, ComponentFactory factory) {
  return Table().emplace(name, std::move(factory)).second;
}

std::unique_ptr<Component> ComponentRegistry::Create(const std::string& name,
                                                     const ComponentOptions& options) {
  auto it = Table().find(name);
  if (it == Table().end()) {
    std::string known;
    for (const auto& [n, f] : Table()) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("components", "unknown component '" + name + "' (known: " + known + ")");
  }
  if (options.participant == nullptr) throw ConfigError(name, "needs a DDS participant");
  return it->second(options);
}

std::vector<std::string> ComponentRegistry::Names() {
  std::vector<std::string> names;
  for (const auto& [n, f] : Table()) names.push_back(n);
  return names;
}

}  // namespace rendezvous

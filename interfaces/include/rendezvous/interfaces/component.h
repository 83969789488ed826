// The component contract: a class with one options argument, registered by name with one
// macro, loadable into a container process with others or alone (as rclcpp_components).
// Components are reached only through the registry, so a component's class lives in its .cpp
// (in an unnamed namespace); its header, if any, holds what tests and tools share with it
// (its Params).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"

namespace rendezvous {

namespace dds {
class Participant;
}

struct ComponentOptions {
  uint32_t robot_id = 0;
  std::string name;                         ///< registered name, e.g. "optimizer"
  ParamNode params;                         ///< this component's YAML section
  dds::Participant* participant = nullptr;  ///< the process's participant (robot domain)
  std::string output_dir = ".";             ///< where results go
  /// Call from any thread (e.g. a DDS callback) when Spin() has work: the container then spins
  /// at once instead of at its next idle tick. May be empty.
  std::function<void()> wake;
};

class Component {
 public:
  virtual ~Component() = default;
  /// Called by the container's loop every few milliseconds; does the component's work.
  virtual void Spin() {}
  /// True when the component has finished its job (the container exits when all are done).
  virtual bool Done() const { return false; }
  /// One line of progress for logs.
  virtual std::string Status() const = 0;
  /// Called once before destruction; writes results.
  virtual void Shutdown() {}
};

using ComponentFactory = std::function<std::unique_ptr<Component>(const ComponentOptions&)>;

class ComponentRegistry {
 public:
  static bool Register(const std::string& name, ComponentFactory factory);
  /// Throws ConfigError naming the unknown component (and listing the known ones), or the
  /// component when `options.participant` is null (every component talks DDS).
  static std::unique_ptr<Component> Create(const std::string& name,
                                           const ComponentOptions& options);
  static std::vector<std::string> Names();
};

}  // namespace rendezvous

#define RENDEZVOUS_COMPONENT_CONCAT2(a, b) a##b
#define RENDEZVOUS_COMPONENT_CONCAT(a, b) RENDEZVOUS_COMPONENT_CONCAT2(a, b)

/// In the component's .cpp, at namespace scope: RENDEZVOUS_REGISTER_COMPONENT(ns::MyComponent,
/// "name")
#define RENDEZVOUS_REGISTER_COMPONENT(Class, name)                                                \
  namespace {                                                                                     \
  const bool RENDEZVOUS_COMPONENT_CONCAT(registered_component_, __COUNTER__) =                    \
      ::rendezvous::ComponentRegistry::Register(name,                                             \
                                                [](const ::rendezvous::ComponentOptions& o)       \
                                                    -> std::unique_ptr<::rendezvous::Component> { \
                                                  return std::make_unique<Class>(o);              \
                                                });                                               \
  }

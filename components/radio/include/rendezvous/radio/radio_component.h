// The radio component: bridges one robot's DDS domain to the team domain (one partition per
// robot) for the Distributed Gauss-Seidel topics, only while a rendezvous is on, through a
// byte-limited asynchronous writer (Fast DDS flow control), with optional random loss. Writes
// radio_links.json (bytes and messages per link and direction) on shutdown.
#pragma once

#include <memory>
#include <string>

#include "rendezvous/interfaces/component.h"

namespace rendezvous::radio {

class RadioComponent : public Component {
 public:
  explicit RadioComponent(const ComponentOptions& options);
  ~RadioComponent() override;

  void Spin() override;
  std::string Status() const override;
  void Shutdown() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::radio

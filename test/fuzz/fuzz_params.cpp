// Fuzz harness: component params YAML (ParamNode::Parse, what ParamNode::LoadFile parses files
// with): every getter on a few keys and sections, the ToYaml round trip, and the FromParams of
// the clock, radio, pyfg_player and optimizer (DGS) sections. Typed errors are expected;
// anything else escapes and crashes.
#include "fuzz_support.h"
#include "rendezvous/clock/lockstep.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/optimizer/dgs.h"
#include "rendezvous/pyfg_player/playback.h"
#include "rendezvous/radio/link_model.h"

namespace {

// Every read of field `name` of `node`, each on its own (one bad field must not hide the rest).
template <typename F>
void FuzzParamsTry(F&& f) {
  try {
    f();
  } catch (const rendezvous::Error&) {
  }
}

void FuzzParamsNode(const rendezvous::ParamNode& node, int depth) {
  using rendezvous::ParamNode;
  for (const char* name : {"a", "b", "c"}) {
    FuzzParamsTry([&] { node.GetDouble(name, 0.5); });
    FuzzParamsTry([&] { node.GetInt(name, 1); });
    FuzzParamsTry([&] { node.GetBool(name, false); });
    FuzzParamsTry([&] { node.GetString(name, "x"); });
    FuzzParamsTry([&] { node.GetIntList(name, {1}); });
    FuzzParamsTry([&] { node.GetStringList(name, {"x"}); });
    FuzzParamsTry([&] { node.GetDoubleList(name, {0.5}); });
    FuzzParamsTry([&] { node.RequireDouble(name); });
    FuzzParamsTry([&] { node.RequireInt(name); });
    FuzzParamsTry([&] { node.RequireString(name); });
    FuzzParamsTry([&] { node.Has(name); });
    FuzzParamsTry([&] { node.Where(name); });
    if (depth < 2) {
      FuzzParamsTry([&] { FuzzParamsNode(node.Section(name), depth + 1); });
      FuzzParamsTry([&] {
        for (const ParamNode& item : node.Items(name)) FuzzParamsNode(item, depth + 1);
      });
    }
  }
  FuzzParamsTry([&] { node.RequireOnlyKeys({"a", "b"}); });
  FuzzParamsTry([&] { ParamNode::Parse(node.ToYaml(), "round-trip"); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using rendezvous::ParamNode;
  ParamNode root;
  try {
    root = ParamNode::Parse(rendezvous::fuzz::AsText(data, size), "params.yaml");
  } catch (const rendezvous::Error&) {
    return 0;
  }
  FuzzParamsNode(root, 0);
  FuzzParamsTry([&] { rendezvous::clock::ClockParams::FromParams(root.Section("clock")); });
  FuzzParamsTry([&] { rendezvous::radio::RadioParams::FromParams(root.Section("radio")); });
  FuzzParamsTry([&] { rendezvous::pyfg_player::PlayerParams::FromParams(root.Section("player")); });
  FuzzParamsTry([&] { rendezvous::optimizer::ReadDgsParams(root.Section("optimizer")); });
  return 0;
}

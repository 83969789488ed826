// Fuzz harness: g2o files (ReadG2oText, what ReadG2o and LoadGraph read files with), in each key
// format. Typed errors are the expected outcome of bad input; anything else escapes and crashes.
#include "fuzz_support.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = rendezvous::fuzz::AsText(data, size);
  for (const auto format : {rendezvous::G2oKeyFormat::kAuto, rendezvous::G2oKeyFormat::kPlain}) {
    try {
      rendezvous::G2oReadOptions options;
      options.key_format = format;
      const rendezvous::PoseGraph graph = rendezvous::ReadG2oText(text, "fuzz.g2o", options);
      if (graph.NumVariables() > 0) rendezvous::SplitIntoRobots(graph, 2);
    } catch (const rendezvous::Error&) {
    }
  }
  return 0;
}

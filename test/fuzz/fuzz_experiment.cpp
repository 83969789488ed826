// Fuzz harness: experiment YAML (ExperimentConfig::FromParams on ParamNode::Parse, what
// ExperimentConfig::Load does with a file). Typed errors are expected; anything else escapes
// and crashes.
#include "experiment.h"
#include "fuzz_support.h"
#include "rendezvous/interfaces/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const rendezvous::ParamNode root =
        rendezvous::ParamNode::Parse(rendezvous::fuzz::AsText(data, size), "experiment.yaml");
    rendezvous::cli::ExperimentConfig::FromParams(root);
  } catch (const rendezvous::Error&) {
  }
  return 0;
}

// Fuzz harness: the csv readers, Kimera-Multi measurements.csv (ReadKimeraMeasurements, what
// ReadKimeraMultiFolder reads each robot's file with) and EuRoC ground truth (ReadEurocCsv);
// the same bytes go to both. Typed errors are expected; anything else escapes and crashes.
#include <sstream>

#include "fuzz_support.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/trajectory_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = rendezvous::fuzz::AsText(data, size);
  try {
    std::istringstream in(text);
    rendezvous::ReadKimeraMeasurements(in, "measurements.csv");
  } catch (const rendezvous::Error&) {
  }
  try {
    std::istringstream in(text);
    rendezvous::ReadEurocCsv(in, "data.csv");
  } catch (const rendezvous::Error&) {
  }
  return 0;
}

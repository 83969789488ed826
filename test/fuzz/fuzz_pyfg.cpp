// Fuzz harness: PyFG files (ReadPyfg) and, when one reads, each robot's playback as the
// pyfg_player component makes it. Typed errors are expected; anything else escapes and crashes.
#include <sstream>

#include "fuzz_support.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/pyfg_io.h"
#include "rendezvous/pyfg_player/playback.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    std::istringstream in(rendezvous::fuzz::AsText(data, size));
    const rendezvous::PyfgDataset d = rendezvous::ReadPyfg(in, "fuzz.pyfg");
    for (uint32_t r = 0; r < d.robots.size(); ++r) {
      rendezvous::pyfg_player::MakePlayback(d, r, r % 2 == 1);
    }
  } catch (const rendezvous::Error&) {
  }
  return 0;
}

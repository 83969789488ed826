// Fuzz harness: PCD files (objects::ReadPcd, the one PCD reader; PCL's reader takes only a
// path, so the bytes go to a scratch file first). Typed errors are expected; anything else
// escapes and crashes.
#include "fuzz_support.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/objects/cloud.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rendezvous::fuzz::ScratchDir() + "/fuzz.pcd";
  rendezvous::fuzz::WriteBytes(path, data, size);
  try {
    rendezvous::objects::ReadPcd(path);
  } catch (const rendezvous::Error&) {
  }
  return 0;
}

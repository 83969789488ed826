// What the fuzz harnesses share: the libFuzzer entry point's signature, a scratch folder for the
// readers that only take a path (PCL's PCD reader, catalogue folders), and bytes as text.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace rendezvous::fuzz {

/// A private folder of this process, created on first use and removed at exit.
const std::string& ScratchDir();

/// Writes `size` bytes to `path` (replacing it). Aborts when the file cannot be written: that is
/// the harness's fault, not the input's.
void WriteBytes(const std::string& path, const uint8_t* data, size_t size);

inline std::string AsText(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace rendezvous::fuzz

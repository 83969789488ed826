// Scratch files for the harnesses (see fuzz_support.h).
#include "fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace rendezvous::fuzz {

namespace {
// The scratch folder's name, in static storage: the exit handler that removes it runs after
// static std::strings are destroyed.
char fuzz_scratch_name[4096];
}  // namespace

const std::string& ScratchDir() {
  static const std::string dir = [] {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "rendezvous_fuzz_XXXXXX").string();
    if (pattern.size() >= sizeof(fuzz_scratch_name) || !mkdtemp(pattern.data())) {
      std::perror("mkdtemp");
      std::abort();
    }
    std::memcpy(fuzz_scratch_name, pattern.c_str(), pattern.size() + 1);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(fuzz_scratch_name, ec);
    });
    return pattern;
  }();
  return dir;
}

void WriteBytes(const std::string& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out.flush()) {
    std::fprintf(stderr, "fuzz harness: cannot write %s\n", path.c_str());
    std::abort();
  }
}

}  // namespace rendezvous::fuzz

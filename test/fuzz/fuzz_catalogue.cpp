// Fuzz harness: object catalogues (objects::ReadCatalogue on a folder). The input is the
// catalogue.yaml; when it holds a line "#PCD", what follows that line becomes models/m.pcd, so
// the model clouds are fuzzed too. models/a.pcd is always there, a valid three-point cloud.
// Typed errors are expected; anything else escapes and crashes.
#include <cstring>
#include <filesystem>
#include <string>

#include "fuzz_support.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/objects/catalogue.h"

namespace {

constexpr char kFuzzCataloguePcd[] =
    "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n0 0 0\n0.1 0 0\n0 0.1 0.2\n";

const std::string& FuzzCatalogueDir() {
  static const std::string dir = [] {
    const std::string d = rendezvous::fuzz::ScratchDir() + "/catalogue";
    std::filesystem::create_directories(d + "/models");
    rendezvous::fuzz::WriteBytes(d + "/models/a.pcd",
                                 reinterpret_cast<const uint8_t*>(kFuzzCataloguePcd),
                                 sizeof(kFuzzCataloguePcd) - 1);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& dir = FuzzCatalogueDir();
  const std::string text = rendezvous::fuzz::AsText(data, size);
  const size_t split = text.find("\n#PCD\n");
  const std::string yaml = split == std::string::npos ? text : text.substr(0, split + 1);
  const std::string pcd = split == std::string::npos ? "" : text.substr(split + 6);
  rendezvous::fuzz::WriteBytes(dir + "/catalogue.yaml",
                               reinterpret_cast<const uint8_t*>(yaml.data()), yaml.size());
  rendezvous::fuzz::WriteBytes(dir + "/models/m.pcd", reinterpret_cast<const uint8_t*>(pcd.data()),
                               pcd.size());
  try {
    rendezvous::objects::ReadCatalogue(dir);
  } catch (const rendezvous::Error&) {
  }
  return 0;
}

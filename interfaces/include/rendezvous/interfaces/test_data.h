// Test helper: where the shared datasets are (RENDEZVOUS_DATA), and skip-or-fail when missing.
#pragma once

#include <cstdlib>
#include <string>

namespace rendezvous {

/// $RENDEZVOUS_DATA, else $RENDEZVOUS_DATA_DEFAULT, else "../shared/data".
std::string DataRoot();
/// Full path of a file or folder under the data root.
std::string DataPath(const std::string& relative);
/// True when the path exists.
bool DataAvailable(const std::string& relative);
/// True when running under CI (CI=true): missing data must fail, not skip.
bool UnderCi();

}  // namespace rendezvous

/// In a gtest body: skip with a message when the dataset is missing, fail under CI=true.
#define RENDEZVOUS_REQUIRE_DATA(relative)                                                   \
  do {                                                                                       \
    if (!::rendezvous::DataAvailable(relative)) {                                            \
      if (::rendezvous::UnderCi()) {                                                         \
        FAIL() << "dataset missing under CI: " << ::rendezvous::DataPath(relative)           \
               << " (set RENDEZVOUS_DATA)";                                                  \
      }                                                                                      \
      GTEST_SKIP() << "dataset missing: " << ::rendezvous::DataPath(relative)                \
                   << " (set RENDEZVOUS_DATA to ../shared/data)";                            \
    }                                                                                        \
  } while (0)

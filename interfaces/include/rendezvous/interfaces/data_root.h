// Where the shared datasets are: $RENDEZVOUS_DATA, and whether a run is under CI (CI=true),
// where a missing dataset is a failure rather than a skip.
#pragma once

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

/// Exit code of a test or benchmark that could not run (missing data, no privileges); ctest's
/// SKIP_RETURN_CODE.
inline constexpr int kSkipExitCode = 77;

}  // namespace rendezvous

// The shared per-test temporary folder (interfaces/test_temp_dir.h) in this component's tests.
#pragma once

#include "rendezvous/interfaces/test_temp_dir.h"

namespace rendezvous::frontend {
using TempDirTest = ::rendezvous::TempDirTest;
}  // namespace rendezvous::frontend

// In a gtest body: skip when a shared dataset is missing, fail under CI=true.
#pragma once

#include <gtest/gtest.h>

#include "rendezvous/interfaces/data_root.h"

/// Skips the test with a message when the dataset is missing; under CI=true fails instead.
#define RENDEZVOUS_REQUIRE_DATA(relative)                                          \
  do {                                                                             \
    if (!::rendezvous::DataAvailable(relative)) {                                  \
      if (::rendezvous::UnderCi()) {                                               \
        FAIL() << "dataset missing under CI: " << ::rendezvous::DataPath(relative) \
               << " (set RENDEZVOUS_DATA)";                                        \
      }                                                                            \
      GTEST_SKIP() << "dataset missing: " << ::rendezvous::DataPath(relative)      \
                   << " (set RENDEZVOUS_DATA to ../shared/data)";                  \
    }                                                                              \
  } while (0)

#!/usr/bin/env bash
# Builds and installs rendezvous with colcon into ./install (run from anywhere).
set -euo pipefail
cd "$(dirname "$0")/../.."
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.ccache}"
# Paths below the checkout's parent become relative in ccache's keys, so another clone of the
# repository (CI's fresh clone) hits the same cache entries.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(cd .. && pwd)}"
colcon build --merge-install --event-handlers console_direct+ "$@" \
  --cmake-args -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON

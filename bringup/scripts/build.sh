#!/usr/bin/env bash
# Builds and installs rendezvous with colcon into ./install (run from anywhere).
set -euo pipefail
cd "$(dirname "$0")/../.."
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.ccache}"
colcon build --merge-install --event-handlers console_direct+ "$@" \
  --cmake-args -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON

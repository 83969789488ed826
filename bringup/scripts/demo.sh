#!/usr/bin/env bash
# Installs missing packages, builds, and runs the main job: the default multi-robot experiment
# on the built-in simulator. Results go to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash bringup/scripts/setup.sh
bash bringup/scripts/build.sh
./install/bin/rendezvous demo --out out/demo "$@"

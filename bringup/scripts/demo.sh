#!/usr/bin/env bash
# Installs missing packages, builds, and runs the main job: the default multi-robot experiment
# on the built-in simulator (4 robots map an object world, meet at the hub, exchange object
# lists over a 10 kB/s radio and optimise over DDS). Results go to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash bringup/scripts/setup.sh
bash bringup/scripts/build.sh
./install/bin/rendezvous run bringup/experiments/objects_4robots.yaml --out out/demo "$@"

#!/usr/bin/env bash
# Installs every Debian 12 package rendezvous needs (skipping those already present).
# Run as root on a fresh Debian 12 machine: bash bringup/scripts/setup.sh
set -euo pipefail

PACKAGES=(
  # toolchain and build
  cmake g++ make ccache pkg-config git ca-certificates
  # colcon: the core and each extension we use (the colcon metapackage alone brings only the
  # core under --no-install-recommends)
  colcon python3-colcon-core python3-colcon-cmake python3-colcon-test-result
  python3-colcon-package-selection python3-colcon-output python3-colcon-library-path
  python3-colcon-parallel-executor python3-colcon-defaults python3-colcon-metadata
  python3-colcon-recursive-crawl python3-colcon-package-information python3-colcon-devtools
  # libraries
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libsuitesparse-dev liboctomap-dev libopencv-dev libpcl-dev libyaml-cpp-dev
  libcli11-dev nlohmann-json3-dev libspectra-dev
  # DDS Security: the certificates (make_certificates.sh) and their checks
  openssl libssl-dev
  # tests and benchmarks
  libgtest-dev libceres-dev python3 iproute2 nftables util-linux
  # the format check of .ci/run
  clang-format
  # bringup/scripts/fuzz.sh: libFuzzer, ASan and UBSan runtimes, llvm-symbolizer
  clang llvm libclang-rt-14-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "[setup] all ${#PACKAGES[@]} Debian packages present"
  exit 0
fi
echo "[setup] installing: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "[setup] error: missing packages and not root; run as root or install them: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "[setup] done"

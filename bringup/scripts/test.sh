#!/usr/bin/env bash
# Installs missing packages, builds, and runs every test inside a private network namespace
# that has only loopback, so no test can reach beyond this host. Ends with ctest's summary.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash bringup/scripts/setup.sh
bash bringup/scripts/build.sh
export RENDEZVOUS_DATA="${RENDEZVOUS_DATA:-$(cd .. && pwd)/shared/data}"
status=0
unshare -n bash -c '
  set -e
  ip link set lo up
  colcon test --merge-install --event-handlers console_direct+ --return-code-on-test-failure \
    --ctest-args --output-on-failure --timeout 900 -j2
' || status=$?
colcon test-result --all >/dev/null 2>&1 || true
summary=$(grep -hE "tests passed, [0-9]+ tests? failed out of" log/latest_test/*/stdout*.log 2>/dev/null | tail -1 || true)
echo
echo "${summary:-ctest summary not found (build or test run failed)}"
exit $status

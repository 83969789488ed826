#!/usr/bin/env bash
# Builds the libFuzzer harnesses of test/fuzz with clang, ASan and UBSan in build-fuzz/ and runs
# each for SECONDS (default 600) on a copy of its committed seeds, leak detection on. A crash,
# hang (> 10 s per input), leak or RSS above 2 GB stops that harness, leaves the input in
# build-fuzz/findings/NAME/ and makes the script exit 1. The last lines of each run's log
# (build-fuzz/logs/NAME.log) are libFuzzer's final stats (execs, coverage).
#   bash bringup/scripts/fuzz.sh [--build-only|--run-only] [--seconds N] [NAME ...]
# (default: every harness; --run-only skips the build, e.g. while another build runs there).
set -euo pipefail
cd "$(dirname "$0")/../.."
ALL=(g2o csv pyfg params experiment pcd catalogue idl)
seconds=600
build_only=0
run_only=0
names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --build-only) build_only=1; shift ;;
    --run-only) run_only=1; shift ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; echo "harnesses: ${ALL[*]}"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) names+=("$1"); shift ;;
  esac
done
[ ${#names[@]} -gt 0 ] || names=("${ALL[@]}")
for n in "${names[@]}"; do
  [ -d "test/fuzz/corpus/$n" ] || { echo "fuzz.sh: no harness '$n' (${ALL[*]})" >&2; exit 2; }
done

export CCACHE_DIR="${CCACHE_DIR:-$HOME/.ccache}"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(cd .. && pwd)}"
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
    -DRENDEZVOUS_FUZZ=ON -DBUILD_TESTING=OFF
fi
targets=()
for n in "${names[@]}"; do targets+=("fuzz_$n"); done
[ "$run_only" -eq 1 ] || cmake --build build-fuzz --target "${targets[@]}"
[ "$build_only" -eq 0 ] || exit 0

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:allocator_may_return_null=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
for n in "${names[@]}"; do
  work="build-fuzz/corpus/$n"
  findings="build-fuzz/findings/$n"
  mkdir -p "$work" "$findings" build-fuzz/logs
  cp -n test/fuzz/corpus/"$n"/* "$work"/
  echo "[fuzz] $n for ${seconds}s (log build-fuzz/logs/$n.log)"
  if ! "build-fuzz/test/fuzz/fuzz_$n" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -detect_leaks=1 -print_final_stats=1 -artifact_prefix="$findings/" \
      "$work" test/fuzz/corpus/"$n" > "build-fuzz/logs/$n.log" 2>&1; then
    echo "[fuzz] $n: FINDING, see build-fuzz/logs/$n.log and $findings/" >&2
    status=1
  fi
  grep -E "^(stat::|Done|#[0-9]+ +DONE)" "build-fuzz/logs/$n.log" | tail -6 || true
done
exit $status

#!/usr/bin/env bash
# Integration tests of the DDS wrapper with real processes on loopback. Usage:
#   PINGPONG=/path/to/dds_pingpong bash dds_test.sh CASE DOMAIN
# CASE: pingpong | large | partitions | many | throttle-named | throttle-legacy | netns
# Each ctest passes its own DOMAIN so concurrent tests never meet. Exit 77 means skipped.
set -euo pipefail
case_name=${1:?case}
domain=${2:?domain}
pingpong=${PINGPONG:?set PINGPONG to the dds_pingpong binary}
timeout_s=${DDS_TEST_TIMEOUT_S:-30}

# run_pair "SUB ARGS" "PUB ARGS": starts the subscriber, then the publisher; both must succeed.
# Prints the publisher's output to $pub_log.
pub_log=$(mktemp)
sub_log=$(mktemp)
trap 'rm -f "$pub_log" "$sub_log"' EXIT
run_pair() {
  local sub_args=$1 pub_args=$2 sub_status=0 pub_status=0
  # shellcheck disable=SC2086
  "$pingpong" sub --domain "$domain" --timeout-s "$timeout_s" $sub_args >"$sub_log" 2>&1 &
  local sub_pid=$!
  # shellcheck disable=SC2086
  "$pingpong" pub --domain "$domain" --timeout-s "$timeout_s" $pub_args >"$pub_log" 2>&1 \
    || pub_status=$?
  wait "$sub_pid" || sub_status=$?
  cat "$sub_log" "$pub_log"
  if [ "$sub_status" -ne 0 ] || [ "$pub_status" -ne 0 ]; then
    echo "FAIL: subscriber exited $sub_status, publisher exited $pub_status"
    exit 1
  fi
}

# Seconds from the first write until all samples were acknowledged, from the publisher's log.
pub_elapsed() { sed -n 's/.*acknowledged after \([0-9.]*\) s.*/\1/p' "$pub_log"; }

case "$case_name" in
  pingpong)
    run_pair "--count 200 --separators 10" "--count 200 --separators 10"
    grep -q "received 200/200 samples intact, 0 corrupt" "$sub_log"
    ;;
  large)
    # 1000 separators * 9 values: ~76 KB per sample, fragmented on UDP, beyond the 100-element
    # bound fastddsgen assumes for unbounded sequences.
    run_pair "--count 20 --separators 1000" "--count 20 --separators 1000"
    grep -q "received 20/20 samples intact, 0 corrupt" "$sub_log"
    ;;
  partitions)
    # A publisher in partition robots_a must not reach a subscriber in robots_b.
    timeout_s=4
    "$pingpong" sub --domain "$domain" --timeout-s 4 --partition robots_b --count 5 --expect-none \
      >"$sub_log" 2>&1 &
    sub_pid=$!
    status=0
    "$pingpong" pub --domain "$domain" --timeout-s 3 --partition robots_a --count 5 \
      >"$pub_log" 2>&1 || status=$?
    sub_status=0
    wait "$sub_pid" || sub_status=$?
    cat "$sub_log" "$pub_log"
    grep -q "no reader matched" "$pub_log" || { echo "FAIL: publisher matched across partitions"; exit 1; }
    [ "$sub_status" -eq 0 ] || { echo "FAIL: subscriber received across partitions"; exit 1; }
    [ "$status" -ne 0 ] || { echo "FAIL: publisher should report no match"; exit 1; }
    # Same partition: delivered.
    run_pair "--partition robots_a --count 5" "--partition robots_a --count 5"
    ;;
  many)
    # Seven participants on one domain: more than Fast DDS's default maxInitialPeersRange (4),
    # so this fails unless the profile widens it.
    pids=()
    for r in 1 2 3 4 5 6; do
      "$pingpong" sub --domain "$domain" --timeout-s "$timeout_s" --count 20 >"$sub_log.$r" 2>&1 &
      pids+=($!)
    done
    # Let every subscriber take its participant id first: the publisher then gets id 6.
    for r in 1 2 3 4 5 6; do
      for _ in $(seq 100); do grep -q "sub: domain" "$sub_log.$r" && break; sleep 0.1; done
    done
    status=0
    "$pingpong" pub --domain "$domain" --timeout-s "$timeout_s" --count 20 --readers 6 \
      >"$pub_log" 2>&1 || status=$?
    for pid in "${pids[@]}"; do wait "$pid" || status=1; done
    cat "$sub_log".* "$pub_log"
    for r in 1 2 3 4 5 6; do
      grep -q "received 20/20 samples intact, 0 corrupt" "$sub_log.$r" || status=1
    done
    rm -f "$sub_log".*
    [ "$status" -eq 0 ] || { echo "FAIL: not every subscriber got every sample"; exit 1; }
    ;;
  throttle-named|throttle-legacy)
    kind=${case_name#throttle-}
    # 20 samples of ~7.6 KB = ~153 KB through 25000 bytes / 100 ms: at least ~0.5 s.
    run_pair "--count 20 --separators 100" "--count 20 --separators 100"
    free=$(pub_elapsed)
    run_pair "--count 20 --separators 100" \
      "--count 20 --separators 100 --limit-bytes 25000 --period-ms 100 --flow-controller $kind"
    limited=$(pub_elapsed)
    echo "unlimited: ${free} s, limited to 25000 B / 100 ms ($kind): ${limited} s"
    awk -v t="$limited" 'BEGIN { exit !(t >= 0.4) }' \
      || { echo "FAIL: the flow controller did not slow the writer down"; exit 1; }
    ;;
  netns)
    if ! unshare -n true 2>/dev/null; then
      if [ "${CI:-}" = "true" ]; then echo "FAIL: unshare -n not permitted under CI"; exit 1; fi
      echo "SKIP: unshare -n is not permitted here (needs root or unprivileged user namespaces)"
      exit 77
    fi
    # A fresh network namespace with loopback only: the participant must come up and two
    # processes must talk.
    PINGPONG="$pingpong" DOMAIN="$domain" SELF="$0" unshare -n bash -c '
      set -euo pipefail
      ip link set lo up
      links=$(ip -o link show | wc -l)
      echo "namespace interfaces: $(ip -o link show | awk -F": " "{print \$2}" | tr "\n" " ")"
      [ "$links" -eq 1 ] || { echo "FAIL: expected only lo in the namespace"; exit 1; }
      "$PINGPONG" probe --domain "$DOMAIN"
      bash "$SELF" pingpong "$DOMAIN"
    '
    # Loopback down: the participant must refuse with a clear message, not come up deaf.
    status=0
    PINGPONG="$pingpong" DOMAIN="$domain" unshare -n bash -c '
      "$PINGPONG" probe --domain "$DOMAIN"
    ' >"$pub_log" 2>&1 || status=$?
    cat "$pub_log"
    [ "$status" -eq 2 ] && grep -q "ip link set lo up" "$pub_log" \
      || { echo "FAIL: expected a clear error with loopback down (exit $status)"; exit 1; }
    ;;
  *)
    echo "unknown case $case_name"
    exit 2
    ;;
esac
echo "PASS: $case_name"

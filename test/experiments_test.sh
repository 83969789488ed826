#!/usr/bin/env bash
# End-to-end experiments over DDS: real container and radio processes on loopback.
# usage: experiments_test.sh CASE   (CASE: dm2 | dm4 | dm16 | lossy | netns | bad_config | crash)
set -u
bin="${RENDEZVOUS_BIN:?}"
data="${RENDEZVOUS_DATA:-${RENDEZVOUS_DATA_DEFAULT:-../shared/data}}"
export RENDEZVOUS_DATA="$data"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
case_name=$1

need_data() {
  if [ ! -e "$data/$1" ]; then
    if [ "${CI:-}" = "true" ]; then echo "FAIL dataset missing under CI: $data/$1"; exit 1; fi
    echo "skip: dataset missing at $data/$1 (set RENDEZVOUS_DATA)"; exit 0
  fi
}

# run_dm FOLDER DOMAIN_BASE: DGS over DDS equals the in-process result within 1e-6.
run_dm() {
  need_data "multi_robot/distributed_mapper/$1"
  cat > "$tmp/e.yaml" <<YAML
experiment:
  name: $1
  dataset: multi_robot/distributed_mapper/$1
  domain_base: $2
  timeout_s: 240
optimizer:
  method: dgs
YAML
  if ! timeout 300 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
    echo "FAIL rendezvous run exited non-zero"; cat "$tmp/stderr.txt"; tail -n 20 "$tmp"/out/robot*/*.log
    exit 1
  fi
  python3 - "$tmp/out/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
d = abs(r["cost_relative_difference"])
print(f"robots {r['robots']}: cost over DDS {r['cost']:.12g}, in process {r['in_process_cost']:.12g}, relative difference {d:.2e}")
assert d < 1e-6, d
assert r["converged"] is True
assert len(r["processes"]) == 2 * r["robots"], r["processes"]
assert all(p["exit_code"] == 0 for p in r["processes"]), r["processes"]
assert r["links"] and all(l["bytes"] > 0 for l in r["links"] if l["messages"] > 0)
for k in ["method", "robots", "poses", "edges", "cost", "iterations", "wall_time_s", "messages",
          "bytes_sent", "payload_min_bytes", "processes", "links"]:
    assert k in r, k
PY
}

case "$case_name" in
  dm2) run_dm example_2robots 0 ;;
  dm4) run_dm example_4robots 3 ;;
  dm16) run_dm example_16robots 8 ;;
  lossy)
    # A radio that drops 20% of the samples and a Jacobi team: late, lost and resent iterates
    # still give exactly the in-process result.
    cat > "$tmp/e.yaml" <<YAML
experiment:
  name: lossy
  dataset: grid
  robots: 4
  grid_side: 3
  domain_base: 14
  timeout_s: 200
radio:
  loss: 0.2
optimizer:
  method: dgs
  jacobi: true
YAML
    if ! timeout 260 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2>&1; then
      echo "FAIL lossy run"; cat "$tmp/stdout.txt"; exit 1
    fi
    python3 - "$tmp/out/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
dropped = sum(l.get("dropped", 0) for l in r["links"])
d = abs(r["cost_relative_difference"])
print(f"dropped {dropped} samples; relative difference to in-process {d:.2e}")
assert dropped > 0, "the radio dropped nothing"
assert d < 1e-6, d
PY
    ;;
  netns)
    # A fresh network namespace with nothing but loopback: the experiment still succeeds.
    if ! unshare -n true 2>/dev/null; then echo "skip: unshare -n not permitted (needs root)"; exit 0; fi
    cat > "$tmp/e.yaml" <<YAML
experiment:
  name: netns
  dataset: grid
  robots: 2
  grid_side: 3
  domain_base: 29
  timeout_s: 120
YAML
    unshare -n bash -c "ip link set lo up && ip -o link show | grep -vq ' lo:' && { echo 'FAIL namespace has more than lo'; exit 1; }; timeout 150 '$bin' run '$tmp/e.yaml' --out '$tmp/out' --quiet" > "$tmp/stdout.txt" 2>&1
    rc=$?
    if [ $rc -ne 0 ]; then echo "FAIL run in a loopback-only namespace exited $rc"; cat "$tmp/stdout.txt"; exit 1; fi
    grep -q "relative difference" "$tmp/stdout.txt" || { echo "FAIL no summary"; exit 1; }
    echo "ok: experiment in a loopback-only network namespace"
    ;;
  bad_config)
    printf 'experiment:\n  name: x\n  robots: many\n' > "$tmp/bad.yaml"
    "$bin" run "$tmp/bad.yaml" --out "$tmp/out" 2> "$tmp/err.txt"; rc=$?
    [ $rc -eq 2 ] || { echo "FAIL malformed experiment exit code $rc (want 2)"; exit 1; }
    grep -q "bad.yaml:3" "$tmp/err.txt" && grep -q "experiment.robots" "$tmp/err.txt" || { echo "FAIL message:"; cat "$tmp/err.txt"; exit 1; }
    printf 'experiment:\n  name: x\nradio:\n  bandwidth: 3\n' > "$tmp/bad2.yaml"
    "$bin" run "$tmp/bad2.yaml" --out "$tmp/out" 2> "$tmp/err2.txt"; rc=$?
    [ $rc -eq 2 ] && grep -q "radio.bandwidth" "$tmp/err2.txt" || { echo "FAIL unknown key:"; cat "$tmp/err2.txt"; exit 1; }
    echo "ok: malformed experiment files name the field"
    ;;
  crash)
    # A robot process that dies makes the run fail (non-zero) instead of hanging.
    cat > "$tmp/e.yaml" <<YAML
experiment:
  name: crash
  dataset: grid
  robots: 2
  grid_side: 3
  domain_base: 27
  timeout_s: 60
YAML
    ( sleep 1.5; pkill -KILL -f "rendezvous_container --robot 1 --domain 28 --components optimizer" ) &
    timeout 90 "$bin" run "$tmp/e.yaml" --out "$tmp/out" > "$tmp/stdout.txt" 2>&1; rc=$?
    wait
    if grep -q "relative difference" "$tmp/stdout.txt"; then echo "skip: the team finished before the kill"; exit 0; fi
    [ $rc -eq 1 ] || { echo "FAIL crashed robot gave exit code $rc"; cat "$tmp/stdout.txt"; exit 1; }
    grep -q "exited with code" "$tmp/stdout.txt" || { echo "FAIL no crash message"; cat "$tmp/stdout.txt"; exit 1; }
    pgrep -f "domain 27 --components" > /dev/null && { echo "FAIL processes left behind"; exit 1; }
    echo "ok: a crashed robot process fails the run and everything is stopped"
    ;;
  *) echo "unknown case $case_name"; exit 2 ;;
esac
exit 0

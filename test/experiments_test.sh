#!/usr/bin/env bash
# End-to-end experiments over DDS: real container and radio processes on loopback.
# usage: experiments_test.sh CASE   (CASE: dm2 | dm4 | dm16 | lossy | wire_faults | restart | hosts |
#                                    netns | bad_config | crash |
#                                    objects | objects_alone | objects_bad_config |
#                                    objects_ambiguous_em | mrclam |
#                                    mrclam_bad_input | mrclam_strip_ids | mrclam_measured |
#                                    mrclam_em |
#                                    tum_cabinet | tum_no_truth | tum_bad_input | condensed |
#                                    condensed_lossy | robust)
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
    echo "skip: dataset missing at $data/$1 (set RENDEZVOUS_DATA)"; exit 77
  fi
}

# kill_at_journal ROBOT DOMAIN BYTES: SIGKILL robot ROBOT's optimizer (on DOMAIN) once its
# journal $tmp/out/robotROBOT/journal.bin exceeds BYTES, while the run $run_pid is alive; sets
# killed=1 if it did.
kill_at_journal() {
  local victim="rendezvous_container --robot $1 --domain $2 --components optimizer" size
  killed=0
  for _ in $(seq 3000); do
    size=$(stat -c %s "$tmp/out/robot$1/journal.bin" 2>/dev/null || echo 0)
    if [ "$size" -gt "$3" ]; then pkill -KILL -f "$victim" && killed=1; break; fi
    kill -0 "$run_pid" 2>/dev/null || break
    sleep 0.02
  done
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

# check_condensed REPORT: the condensed team over DDS equals the in-process team, every sample
# within one Ethernet frame (1400 bytes).
check_condensed() {
  python3 - "$1" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
d = abs(r["cost_relative_difference"])
print(f"condensed over DDS: cost {r['cost']:.12g}, in process {r['in_process_cost']:.12g}, "
      f"relative difference {d:.2e}, {r['messages']} messages, {r['bytes_sent']['total']} bytes, "
      f"largest {r['max_message_bytes']} bytes")
assert r["method"] == "condensed"
assert d < 1e-9, d
assert 0 < r["max_message_bytes"] <= 1400, r["max_message_bytes"]
for name, res in r["robot_results"].items():
    assert res["max_message_bytes"] <= 1400, (name, res["max_message_bytes"])
    assert res["rejected_samples"] == 0, (name, res)
    assert res["converged"] is True, (name, res)
assert all(p["exit_code"] == 0 for p in r["processes"]), r["processes"]
assert sum(l["bytes"] for l in r["links"]) > 0
assert r["merged_converged"] is True and r["merged_cost"] <= r["cost"] * (1 + 1e-12), r["merged_cost"]
PY
}

case "$case_name" in
  condensed)
    exp="$(dirname "$0")/../bringup/experiments/condensed_grid_4robots.yaml"
    if ! timeout 200 "$bin" run "$exp" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL condensed run"; cat "$tmp/stderr.txt"; tail -n 20 "$tmp"/out/robot*/*.log; exit 1
    fi
    check_condensed "$tmp/out/report.json" || exit 1
    ;;
  condensed_lossy)
    # distributed-mapper's 9 robots (40 ordered pairs of peers, each its own DDS instance)
    # through a radio that drops 30 % of the samples: the unanswered requests are resent until
    # every robot holds every peer's condensed graph.
    need_data multi_robot/distributed_mapper/example_9robots
    cat > "$tmp/e.yaml" <<YAML
experiment:
  name: condensed_lossy
  dataset: multi_robot/distributed_mapper/example_9robots
  domain_base: 90
  timeout_s: 200
radio:
  loss: 0.3
optimizer:
  method: condensed
YAML
    if ! timeout 260 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL condensed lossy run"; cat "$tmp/stderr.txt"; tail -n 20 "$tmp"/out/robot*/*.log; exit 1
    fi
    check_condensed "$tmp/out/report.json" || exit 1
    python3 - "$tmp/out/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
dropped = sum(l.get("dropped", 0) for l in r["links"])
print(f"dropped {dropped} samples")
assert dropped > 0, "the radio dropped nothing"
PY
    ;;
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
  wire_faults)
    # Faults on every radio datagram (30 % lost, 10 % duplicated, 10 % reordered, 1 ms delay):
    # Fast DDS's reliable protocol repairs them, so DGS over DDS still equals the in-process
    # (fault-free) solve on distributed-mapper's 4-robot graph.
    need_data multi_robot/distributed_mapper/example_4robots
    cat > "$tmp/e.yaml" <<YAML
experiment:
  name: wire_faults
  dataset: multi_robot/distributed_mapper/example_4robots
  domain_base: 110
  timeout_s: 300
radio:
  wire_faults: {loss: 0.3, duplicate: 0.1, reorder: 0.1, delay_ms: 1, seed: 5}
optimizer:
  method: dgs
YAML
    if ! timeout 360 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2>&1; then
      echo "FAIL wire_faults run"; cat "$tmp/stdout.txt"; tail -n 20 "$tmp"/out/robot*/*.log; exit 1
    fi
    python3 - "$tmp/out/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
f = r["wire_faults"]
d = abs(r["cost_relative_difference"])
print(f"{f['datagrams']} datagrams: {f['dropped']} dropped, {f['duplicated']} duplicated, "
      f"{f['reordered']} reordered; relative difference to in-process {d:.2e}")
assert len(f["radios"]) == r["robots"], f["radios"]
assert 0.2 * f["datagrams"] < f["dropped"] < 0.4 * f["datagrams"], f
assert f["duplicated"] > 0 and f["reordered"] > 0, f
assert d < 1e-6, d
assert r["converged"] is True
PY
    ;;
  restart)
    # Robot 1's optimizer is killed (SIGKILL) mid-run; the runner starts it again, it replays
    # its journal and rejoins: the team (two stages, then the refinement) still equals the
    # in-process solve.
    need_data multi_robot/distributed_mapper/example_4robots
    cat > "$tmp/e.yaml" <<YAML
experiment:
  name: restart
  dataset: multi_robot/distributed_mapper/example_4robots
  domain_base: 115
  timeout_s: 300
  restarts: 1
radio:
  bytes_per_second: 20000
optimizer:
  method: dgs-refine
YAML
    timeout 360 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2>&1 &
    run_pid=$!
    # Kill once robot 1 has journalled a good part of its rounds (about 40 % of the ~70 kB a
    # whole run journals: inside the refinement).
    kill_at_journal 1 116 30000
    wait $run_pid; rc=$?
    [ $killed -eq 1 ] || { echo "FAIL the run ended before robot 1 was killed"; cat "$tmp/stdout.txt"; exit 1; }
    [ $rc -eq 0 ] || { echo "FAIL restarted run exited $rc"; cat "$tmp/stdout.txt"; tail -n 20 "$tmp"/out/robot1/*.log; exit 1; }
    grep -h "resumed from" "$tmp"/out/robot1/optimizer.restart1.log || { echo "FAIL no resume message"; exit 1; }
    python3 - "$tmp/out/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
d = abs(r["cost_relative_difference"])
res = r["robot_results"]["robot1"]
print(f"restarts {r['restarts']}; robot 1 replayed {res['resumed_from_journal']}; "
      f"relative difference to in-process {d:.2e}")
assert r["restarts"]["robot1"] == 1, r["restarts"]
assert res["resumed_from_journal"]["iterates"] > 0, res
assert d < 1e-6, d
assert r["converged"] is True
PY
    ;;
  lost)
    # Robot 2's optimizer is killed (SIGKILL) during the two stages and never returns
    # (restarts 0): after lost_after_s of silence the others drop it, finish, and the report
    # says which part of the map is missing; the survivors' map is near their own graph's
    # optimum. Shares domains with `restart` (RESOURCE_LOCK).
    cat > "$tmp/e.yaml" <<YAML
experiment:
  name: lost
  dataset: grid
  robots: 4
  grid_side: 4
  domain_base: 115
  timeout_s: 200
  lost_after_s: 6
radio:
  bytes_per_second: 20000
optimizer:
  method: dgs
YAML
    timeout 260 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2>&1 &
    run_pid=$!
    kill_at_journal 2 117 2000
    wait $run_pid; rc=$?
    [ $killed -eq 1 ] || { echo "FAIL the run ended before robot 2 was killed"; cat "$tmp/stdout.txt"; exit 1; }
    [ $rc -eq 0 ] || { echo "FAIL run without robot 2 exited $rc"; cat "$tmp/stdout.txt"; tail -n 5 "$tmp"/out/robot*/optimizer.log; exit 1; }
    grep -h "robot 2 lost" "$tmp/stdout.txt" || { echo "FAIL no missing-part line"; cat "$tmp/stdout.txt"; exit 1; }
    python3 - "$tmp/out" <<'PY'
import json, sys
out = sys.argv[1]
r = json.load(open(out + "/report.json"))
print(f"lost {r['lost_robots']}; missing {r['missing']}; survivors cost {r['survivors_cost']:.6g}, "
      f"optimum {r['survivors_optimum_cost']:.6g}, gap {r['survivors_cost_relative_gap']:.3e}; "
      f"ate {r['ate_m']}")
assert r["lost_robots"] == [2], r["lost_robots"]
assert r["complete"] is False
m = r["missing"][0]
assert m["robot"] == 2 and m["poses"] == 64 and m["inter_robot_edges"] > 0, m
assert r["survivors_poses"] == 192, r["survivors_poses"]
for k in ("robot0", "robot1", "robot3"):
    assert r["robot_results"][k]["lost_robots"] == [2], (k, r["robot_results"][k])
assert "robot2" not in r["robot_results"]
assert r["survivors_cost_relative_gap"] < 0.05, r["survivors_cost_relative_gap"]
assert set(r["ate_m"].keys()) == {"robot0", "robot1", "robot3"}, r["ate_m"]
n = sum(1 for line in open(out + "/result.g2o") if line.startswith("VERTEX_SE3"))
assert n == 192, n
PY
    ;;
  hosts)
    # Several hosts for real: each robot in its own network namespace, joined by veth links
    # through a bridge and shaped (2 Mbit/s, 1 % loss; netem, or tbf and nftables on a kernel
    # without netem) with 2 ms of delay on every radio datagram (radio.wire_faults); DGS over those links
    # equals the in-process solve, the traffic crossed the veths, and the namespaces are gone.
    need_data multi_robot/distributed_mapper/example_4robots
    cat > "$tmp/e.yaml" <<YAML
experiment:
  name: hosts
  dataset: multi_robot/distributed_mapper/example_4robots
  domain_base: 130
  timeout_s: 300
hosts:
  mode: netns
  rate_kbit: 2000
  loss: 0.01
radio:
  wire_faults: {delay_ms: 2}
optimizer:
  method: dgs
YAML
    if ! timeout 360 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2>&1; then
      echo "FAIL hosts run"; cat "$tmp/stdout.txt"; tail -n 20 "$tmp"/out/robot*/*.log; exit 1
    fi
    python3 - "$tmp/out/report.json" <<'PY' || exit 1
import json, subprocess, sys
r = json.load(open(sys.argv[1]))
d = abs(r["cost_relative_difference"])
n = r["network"]
for h in n["hosts"]:
    print(f"robot {h['robot']} in {h['namespace']} at {h['address']}: sent {h['tx_bytes']} B "
          f"in {h['tx_packets']} packets, received {h['rx_bytes']} B, dropped {h['dropped_packets']}")
print(f"shaper {n['shaper']}; relative difference to in-process {d:.2e}")
assert n["shaper"] in ("netem", "tbf+nftables"), n["shaper"]
assert sum(h["dropped_packets"] for h in n["hosts"]) > 0, "1 % loss dropped nothing"
assert n["mode"] == "netns" and len(n["hosts"]) == r["robots"], n
assert len({h["address"] for h in n["hosts"]}) == r["robots"]
for h in n["hosts"]:
    assert h["interfaces"] == ["lo", "v0"], h
    assert h["tx_bytes"] > 1000 and h["rx_bytes"] > 1000, h
assert d < 1e-6, d
assert r["converged"] is True
left = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
for h in n["hosts"]:
    assert h["namespace"] not in left, ("namespace left behind", h["namespace"], left)
PY
    ;;
  netns)
    # A fresh network namespace with nothing but loopback: the experiment still succeeds.
    if ! unshare -n true 2>/dev/null; then
      if [ "${CI:-}" = "true" ]; then echo "FAIL unshare -n not permitted under CI (needs root)"; exit 1; fi
      echo "skip: unshare -n not permitted (needs root)"; exit 77
    fi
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
  robust)
    # optimizer.robust over DDS: the outliers of grid1000_10p are rejected in process (PCM,
    # GNC-TLS around DGS), the DDS team solves the rest and matches the in-process result.
    need_data "multi_robot/outliers/grid1000_10p_outliers/measurements.g2o"
    # As a per-robot folder (GTSAM symbols, 250 poses per robot): experiments read a single
    # file dataset as PyFG.
    mkdir -p "$tmp/grid1000"
    python3 - "$data/multi_robot/outliers/grid1000_10p_outliers/measurements.g2o" "$tmp/grid1000" <<'PY'
import sys
files = [open(f"{sys.argv[2]}/{r}.g2o", "w") for r in range(4)]
sym = lambda i: ((97 + i // 250) << 56) | i
for line in open(sys.argv[1]):
    t = line.split()
    if not t:
        continue
    i, j = int(t[1]), int(t[2])
    files[i // 250].write(" ".join([t[0], str(sym(i)), str(sym(j))] + t[3:]) + "\n")
PY
    cat > "$tmp/e.yaml" <<YAML
experiment:
  name: robust
  dataset: $tmp/grid1000
  domain_base: 95
  timeout_s: 300
optimizer:
  method: dgs-refine
  robust: pcm+gnc
YAML
    if ! timeout 380 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL rendezvous run exited non-zero"; cat "$tmp/stderr.txt"; exit 1
    fi
    python3 - "$tmp/out/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"robust {r['robust']}: rejected {r['rejected_count']} of {r['loop_closures']} loop closures, "
      f"cost over DDS {r['cost']:.10g}, in process {r['in_process_cost']:.10g}")
assert r["robust"] == "pcm+gnc" and 45 <= r["rejected_count"] <= 55, r["rejected_count"]
assert len(r["rejected_edges"]) == r["rejected_count"]
assert sum(p["count"] for p in r["rejected_edges_per_robot_pair"]) == r["rejected_count"]
assert abs(r["cost_relative_difference"]) < 1e-6, r["cost_relative_difference"]
assert r["gnc"]["weight_bytes"] > 0 and r["pcm"]["bytes"] > 0
PY
    printf 'experiment:\n  name: x\noptimizer:\n  method: dgs\n  robust: maybe\n' > "$tmp/bad.yaml"
    "$bin" run "$tmp/bad.yaml" --out "$tmp/out2" 2> "$tmp/err.txt"; rc=$?
    [ $rc -eq 2 ] && grep -q "bad.yaml:5.*optimizer.robust.*unknown robust mode 'maybe'" "$tmp/err.txt" \
      || { echo "FAIL bad robust rc $rc:"; cat "$tmp/err.txt"; exit 1; }
    printf 'experiment:\n  name: x\n  dataset: multi_robot/mrclam\noptimizer:\n  robust: gnc\n' > "$tmp/pyfg.yaml"
    "$bin" run "$tmp/pyfg.yaml" --out "$tmp/out3" 2> "$tmp/err2.txt"; rc=$?
    [ $rc -eq 2 ] && grep -q "optimizer.robust.*pose-graph and object experiments only" "$tmp/err2.txt" \
      || { echo "FAIL robust in a PyFG experiment rc $rc:"; cat "$tmp/err2.txt"; exit 1; }
    echo "ok: robust experiment"
    ;;
  bad_config)
    printf 'experiment:\n  name: x\n  robots: many\n' > "$tmp/bad.yaml"
    "$bin" run "$tmp/bad.yaml" --out "$tmp/out" 2> "$tmp/err.txt"; rc=$?
    [ $rc -eq 2 ] || { echo "FAIL malformed experiment exit code $rc (want 2)"; exit 1; }
    grep -q "bad.yaml:3" "$tmp/err.txt" && grep -q "experiment.robots" "$tmp/err.txt" || { echo "FAIL message:"; cat "$tmp/err.txt"; exit 1; }
    printf 'experiment:\n  name: x\nradio:\n  bandwidth: 3\n' > "$tmp/bad2.yaml"
    "$bin" run "$tmp/bad2.yaml" --out "$tmp/out" 2> "$tmp/err2.txt"; rc=$?
    [ $rc -eq 2 ] && grep -q "radio.bandwidth" "$tmp/err2.txt" || { echo "FAIL unknown key:"; cat "$tmp/err2.txt"; exit 1; }
    printf 'experiment:\n  name: x\n  lost_after_s: -1\n' > "$tmp/bad3.yaml"
    "$bin" run "$tmp/bad3.yaml" --out "$tmp/out" 2> "$tmp/err3.txt"; rc=$?
    [ $rc -eq 2 ] && grep -q "bad3.yaml:3" "$tmp/err3.txt" && grep -q "experiment.lost_after_s" "$tmp/err3.txt" || { echo "FAIL lost_after_s:"; cat "$tmp/err3.txt"; exit 1; }
    printf 'experiment:\n  name: x\n  lost_after_s: 5\noptimizer:\n  method: condensed\n' > "$tmp/bad4.yaml"
    "$bin" run "$tmp/bad4.yaml" --out "$tmp/out" 2> "$tmp/err4.txt"; rc=$?
    [ $rc -eq 2 ] && grep -q "experiment.lost_after_s" "$tmp/err4.txt" || { echo "FAIL lost_after_s with condensed:"; cat "$tmp/err4.txt"; exit 1; }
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
    # The kill follows the robot's process as soon as it exists, so the team cannot finish first.
    victim="rendezvous_container --robot 1 --domain 28 --components optimizer"
    ( for _ in $(seq 300); do pkill -KILL -f "$victim" && break; sleep 0.02; done ) &
    timeout 90 "$bin" run "$tmp/e.yaml" --out "$tmp/out" > "$tmp/stdout.txt" 2>&1; rc=$?
    wait
    if grep -q "relative difference" "$tmp/stdout.txt"; then echo "skip: the team finished before the kill"; exit 77; fi
    [ $rc -eq 1 ] || { echo "FAIL crashed robot gave exit code $rc"; cat "$tmp/stdout.txt"; exit 1; }
    grep -q "exited with code" "$tmp/stdout.txt" || { echo "FAIL no crash message"; cat "$tmp/stdout.txt"; exit 1; }
    pgrep -f "domain 27 --components" > /dev/null && { echo "FAIL processes left behind"; exit 1; }
    echo "ok: a crashed robot process fails the run and everything is stopped"
    ;;
  objects)
    # The README's main job: 4 robots map the object world, exchange object lists over the
    # radio, optimise over DDS; exports and report fields as documented.
    exp="$(dirname "$0")/../bringup/experiments/objects_4robots.yaml"
    sed 's/domain_base: 10/domain_base: 30/' "$exp" > "$tmp/e.yaml"
    if ! timeout 600 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL rendezvous run exited non-zero"; cat "$tmp/stderr.txt"; tail -n 20 "$tmp"/out/robot*/*.log; exit 1
    fi
    cat "$tmp/stdout.txt"
    for f in report.json report.html map.bt objects.json objects.ply robot0.tum robot1.tum robot2.tum robot3.tum; do
      [ -s "$tmp/out/$f" ] || { echo "FAIL missing $f"; exit 1; }
    done
    # Every robot's map_export wrote its own map (OctoMap reads each map.bt: --robot-maps below).
    for k in 0 1 2 3; do
      for f in map.bt objects.json objects.ply map_trajectory.tum map_export.json; do
        [ -s "$tmp/out/robot$k/$f" ] || { echo "FAIL missing robot$k/$f"; exit 1; }
      done
    done
    python3 - "$tmp/out/report.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
robots = [f"robot{k}" for k in range(4)]
for k in ["ate_m", "object_position_rmse_m", "memory_bytes", "link_setup_bytes", "processes", "teams"]:
    assert k in r, k
assert r["inter_robot_edges"] > 0, "no inter-robot constraint through objects"
assert r["objects_seen_by_several_robots"] >= 2, r["objects_seen_by_several_robots"]
for k in robots:
    assert r["ate_m"][k] < 0.5, (k, r["ate_m"][k])
    # Distributed (two stages and refinement, over DDS) against the centralized solve of the
    # same graph: within 1 %.
    assert r["ate_m"][k] <= 1.01 * r["ate_centralized_m"][k] + 0.001, (k, r["ate_m"][k], r["ate_centralized_m"][k])
    om, pc = r["memory_bytes"]["object_map"][k], r["memory_bytes"]["point_cloud_map"][k]
    assert 0 < om and pc > 100 * om, (k, om, pc)
    so, sc = r["link_setup_bytes"]["objects"][k], r["link_setup_bytes"]["point_clouds_estimate"][k]
    assert 0 < so and sc > 100 * so, (k, so, sc)
assert r["object_position_rmse_m"] < 0.3, r["object_position_rmse_m"]
# Each robot's own map (robotK/objects.json from its map_export), evaluated on its own.
assert r["map_source"].startswith("robot"), r["map_source"]
for k in robots:
    m = r["maps"][k]
    objs = json.load(open(f"{sys.argv[1].rsplit('/', 1)[0]}/{k}/objects.json"))
    assert objs["format"] == "rendezvous.object_map" and len(objs["objects"]) == m["objects_mapped"], (k, m)
    assert m["objects_mapped"] > 0 and m["occupied_leaves"] > 0, (k, m)
    assert m["object_position_rmse_m"] < 0.3, (k, m)
    assert m["frame"] == "team", (k, m)  # every robot took part in an online team run
# Online: team runs of Distributed Gauss-Seidel during the mission, each against the
# centralized optimum of the same graph.
tl = r["timeline"]
assert tl, ("no team run completed during the mission", r["online_runs_abandoned"])
for e in tl:
    assert len(e["robots"]) >= 2 and e["constraints"] > 0, e
    assert e["t_end_s"] > e["t_s"] > 0, e
    # Refined online over the radio: at the optimum, the ATE within 1 % of the centralized one.
    assert e["cost"] <= 1.0001 * e["cost_centralized"] + 1e-6, e
    assert e["ate_ratio"] <= 1.01, e
assert any(e["warm_start"] for e in tl) or len(tl) == 1, ("no warm-started run", tl)
assert all(p["exit_code"] == 0 for p in r["processes"]), r["processes"]
print(f"ok: ATE {[round(r['ate_m'][k], 3) for k in robots]}, objects RMSE {r['object_position_rmse_m']:.3f} m, "
      f"memory ratio {r['memory_ratio_point_cloud_over_object']:.0f}, link setup ratio (estimate) "
      f"{r['link_setup_ratio_point_clouds_estimate_over_objects']:.0f}, {len(tl)} online team runs "
      f"(worst ATE ratio {r['online_worst_ate_ratio']:.4f})")
PY
    "${RENDEZVOUS_CHECK_MAP:?}" "$tmp/out" --robot-maps 4 || { echo "FAIL map.bt does not match the ground truth"; exit 1; }
    ;;
  objects_under_load)
    # One seed, one result: the same run idle and with two busy loops competing for the cores
    # gives the same constraints, costs, objects and ATE (the clock is paced by the data).
    exp="$(dirname "$0")/../bringup/experiments/objects_4robots.yaml"
    sed 's/domain_base: 10/domain_base: 40/; s/seed: 1/seed: 3/' "$exp" > "$tmp/e.yaml"
    for mode in idle loaded; do
      hogs=()
      if [ "$mode" = loaded ]; then
        # Niced so that CI stays short; they still take every cycle the run leaves idle.
        for i in 1 2; do nice -n 10 bash -c "while :; do :; done" & hogs+=($!); done
      fi
      rc=0
      # Three robots keep the two runs short; they meet and optimise online as the four do.
      timeout 900 "$bin" run "$tmp/e.yaml" --robots 3 --out "$tmp/$mode" --quiet > "$tmp/$mode.txt" 2>&1 || rc=$?
      for h in "${hogs[@]}"; do kill "$h" 2>/dev/null; done
      [ $rc -eq 0 ] || { echo "FAIL ($mode) rendezvous run exited $rc"; tail -n 30 "$tmp/$mode.txt"; exit 1; }
    done
    python3 - "$tmp/idle/report.json" "$tmp/loaded/report.json" <<'PY' || exit 1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["inter_robot_edges"] > 0, "no inter-robot constraint"
assert a["inter_robot_edges"] == b["inter_robot_edges"], (a["inter_robot_edges"], b["inter_robot_edges"])
assert a["edges"] == b["edges"] and a["poses"] == b["poses"], (a["edges"], b["edges"], a["poses"], b["poses"])
assert [t["robots"] for t in a["teams"]] == [t["robots"] for t in b["teams"]], (a["teams"], b["teams"])
def close(x, y):
    return abs(x - y) <= 1e-9 * max(1.0, abs(x), abs(y))
for ta, tb in zip(a["teams"], b["teams"]):
    for k in ["cost_distributed", "cost_centralized"]:
        assert close(ta[k], tb[k]), (k, ta[k], tb[k])
for k in a["ate_m"]:
    assert close(a["ate_m"][k], b["ate_m"][k]), (k, a["ate_m"][k], b["ate_m"][k])
assert len(a["objects"]) == len(b["objects"]), (len(a["objects"]), len(b["objects"]))
# The online team runs: the same runs, at the same clock times, with the same costs.
assert a["timeline"], ("no online team run completed", a["online_runs_abandoned"])
assert len(a["timeline"]) == len(b["timeline"]), (a["timeline"], b["timeline"])
for ea, eb in zip(a["timeline"], b["timeline"]):
    for k in ["run", "t_s", "t_end_s", "robots", "constraints"]:
        assert ea[k] == eb[k], (k, ea[k], eb[k])
    for k in ["cost", "cost_centralized", "ate_m"]:
        assert close(ea[k], eb[k]), (k, ea[k], eb[k])
assert [x["run"] for x in a["online_runs_abandoned"]] == [x["run"] for x in b["online_runs_abandoned"]]
print(f"ok: idle and loaded runs agree: {a['inter_robot_edges']} inter-robot edges, teams "
      f"{[t['robots'] for t in a['teams']]}, costs {[t['cost_distributed'] for t in a['teams']]}, "
      f"{len(a['timeline'])} online runs {[e['cost'] for e in a['timeline']]}")
PY
    ;;
  objects_alone)
    # Robots that never meet (no hub visits), or that see no object at all, still end with
    # their own maps.
    for variant in "hub_visits: 0|objects_per_class: 1" "hub_visits: 2|objects_per_class: 0"; do
      cat > "$tmp/e.yaml" <<YAML
experiment:
  name: objects_alone
  dataset: objects
  robots: 2
  seed: 4
  domain_base: 34
  timeout_s: 400
simulator:
  ${variant%%|*}
  ${variant##*|}
objects:
  speedup: 10
YAML
      rm -rf "$tmp/out"
      if ! timeout 450 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
        echo "FAIL ($variant) rendezvous run exited non-zero"; cat "$tmp/stderr.txt"; tail -n 20 "$tmp"/out/robot*/*.log; exit 1
      fi
      python3 - "$tmp/out/report.json" "$variant" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
assert r["inter_robot_edges"] == 0, r["inter_robot_edges"]
assert len(r["teams"]) == 2, r["teams"]
for k in ["robot0", "robot1"]:
    assert r["ate_m"][k] < 1.0, (k, r["ate_m"][k])
# The landmark scores under MR.CLAM's names, one-to-one against the world's true objects.
l = r["landmarks"]
assert l["count"] == r["objects_mapped"] and l["true_count"] == r["objects_true"], l
assert set(l["count_per_robot"]) == {"robot0", "robot1"}, l
assert 0 <= l["matched"] <= min(l["count"], l["true_count"]), l
assert (l["position_rmse_m"] is None) == (l["matched"] == 0), l
assert l["position_rmse_m"] is None or 0 <= l["position_rmse_m"] <= l["gate_m"], l
print(f"ok ({sys.argv[2]}): each robot kept its own map, ATE {r['ate_m']}, {len(r['objects'])} objects, landmarks {l}")
PY
      for f in robot0.tum robot1.tum map.bt objects.json report.html robot0/map.bt robot1/map.bt robot0/objects.json \
               robot1/objects.json; do [ -s "$tmp/out/$f" ] || { echo "FAIL missing $f"; exit 1; }; done
      # Lone robots: each map in its own odometry frame, an OctoMap with occupied leaves.
      python3 - "$tmp/out/report.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
for k in ["robot0", "robot1"]:
    assert r["maps"][k]["frame"] == "odometry" and r["maps"][k]["occupied_leaves"] > 0, (k, r["maps"][k])
PY
    done
    ;;
  objects_ambiguous_em)
    # Probabilistic data association over DDS on an ambiguous object world (same-class objects
    # close together, many false positives): the experiment file's EM, the hard Hungarian
    # baseline and nearest, one full mission each (the README's table); the reports score all
    # three against the regenerated world.
    exp="$(dirname "$0")/../bringup/experiments/objects_ambiguous_em.yaml"
    cp "$exp" "$tmp/em.yaml"
    sed "s/association: em/association: hard/" "$exp" > "$tmp/hard.yaml"
    sed "s/association: em/association: nearest/" "$exp" > "$tmp/nearest.yaml"
    for m in em hard nearest; do
      if ! timeout 950 "$bin" run "$tmp/$m.yaml" --out "$tmp/$m" --quiet > "$tmp/stdout_$m.txt" 2> "$tmp/stderr_$m.txt"; then
        echo "FAIL rendezvous run ($m) exited non-zero"; cat "$tmp/stderr_$m.txt"; tail -n 20 "$tmp/$m"/robot*/*.log; exit 1
      fi
    done
    python3 - "$tmp" <<'PY' || exit 1
import json, sys
r = {m: json.load(open(f"{sys.argv[1]}/{m}/report.json")) for m in ["em", "hard", "nearest"]}
for m, x in r.items():
    assert x["association"] == m, (m, x["association"])
    lm = x["landmarks"]
    for k in ["count", "count_per_robot", "true_count", "matched", "position_rmse_m", "gate_m",
              "association_accuracy"]:
        assert k in lm, (m, k)
    a = lm["association_accuracy"]
    for k in ["within_robots", "true_detections", "correct", "unassociated", "false_positives",
              "false_positives_on_landmarks", "measured", "per_robot"]:
        assert k in a, (m, k)
    assert a["true_detections"] > 50 and 0 < a["within_robots"] <= 1, (m, a)
    assert a["correct"] <= a["true_detections"] and a["false_positives"] > 0, (m, a)
    assert set(a["per_robot"]) == {"robot0", "robot1"}, a
    assert lm["true_count"] == 15 and lm["count"] > 0, (m, lm)
    assert all(p["exit_code"] == 0 for p in x["processes"]), x["processes"]
    for k in range(2):
        mission = json.load(open(f"{sys.argv[1]}/{m}/robot{k}/mission.json"))
        assert mission["association"] == m, (m, k)
        assert ("semantic" in mission) == (m != "nearest"), (m, k)
        assoc = json.load(open(f"{sys.argv[1]}/{m}/robot{k}/associations.json"))
        assert assoc["association"] == m and len(assoc["detections"]) == mission["detections"], (m, k)
def err(m): return abs(r[m]["landmarks"]["count"] - r[m]["landmarks"]["true_count"])
em, hard, near = (r[m]["landmarks"] for m in ["em", "hard", "nearest"])
# Measured on this world (README): EM's landmark count error no worse than hard's and its ATE
# no worse (within 2 cm); both SemanticSlam associations give far more true detections their
# object's landmark than nearest, whose detections without a model alignment have none.
assert err("em") <= err("hard"), (em["count"], hard["count"])
assert max(r["em"]["ate_m"].values()) <= max(r["hard"]["ate_m"].values()) + 0.02, (r["em"]["ate_m"], r["hard"]["ate_m"])
for m in ["em", "hard"]:
    assert r[m]["landmarks"]["association_accuracy"]["within_robots"] > near["association_accuracy"]["within_robots"] + 0.1, m
print("ok: " + "; ".join(
    f"{m}: {r[m]['landmarks']['count']} landmarks ({r[m]['landmarks']['true_count']} true), RMSE "
    f"{r[m]['landmarks']['position_rmse_m']:.3f} m, association {r[m]['landmarks']['association_accuracy']['within_robots']:.3f}, "
    f"ATE {max(r[m]['ate_m'].values()):.3f} m" for m in ["nearest", "em", "hard"]))
PY
    ;;
  objects_point_clouds)
    # The baseline: two robots meet once and send each other their voxel maps in 1400-byte
    # chunks instead of object lists; the report measures what crossed, on the wire too.
    cat > "$tmp/e.yaml" <<YAML
experiment:
  name: objects_point_clouds
  dataset: objects
  robots: 2
  seed: 4
  domain_base: 37
  timeout_s: 400
radio:
  bytes_per_second: 100000
simulator:
  hub_visits: 2
objects:
  speedup: 0
  exchange: point_clouds
YAML
    rm -rf "$tmp/out"
    if ! timeout 450 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL rendezvous run exited non-zero"; cat "$tmp/stderr.txt"; tail -n 20 "$tmp"/out/robot*/*.log; exit 1
    fi
    python3 - "$tmp/out/report.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
assert r["exchange"] == "point_clouds", r["exchange"]
assert r["inter_robot_edges"] == 0, r["inter_robot_edges"]  # no object lists: no object constraints
assert "point_clouds_estimate" not in r["link_setup_bytes"], r["link_setup_bytes"].keys()
for k in ["robot0", "robot1"]:
    assert r["link_setup_bytes"]["objects"][k] == 0, r["link_setup_bytes"]
    assert r["link_setup_bytes"]["point_clouds"][k] > 10000, r["link_setup_bytes"]
    assert r["link_setup_wire_bytes"][k] >= r["link_setup_bytes"]["point_clouds"][k], (r["link_setup_wire_bytes"], k)
pairs = r["link_setup_pairs"]
assert len(pairs) == 2, pairs
for p in pairs:
    assert p["wire_bytes"] >= p["payload_bytes"] > 0, p
    assert p["seconds"] == "incomplete" or p["chunks_received"] == p["chunks_total"], p
print(f"ok: clouds crossed {[(p['from'], p['to'], p['payload_bytes'], p['wire_bytes'], p['seconds']) for p in pairs]}")
PY
    ;;
  objects_local_maps)
    # Local maps instead of object lists (Lazaro et al. Sec. IV-B/C): two robots send their last
    # keyframes and the objects measured there in samples of at most 1400 bytes; the lower id
    # aligns them through its candidate pool. The accepted pose-pose edges are scored against
    # the simulator's true relative poses.
    cat > "$tmp/e.yaml" <<YAML
experiment:
  name: objects_local_maps
  dataset: objects
  robots: 2
  seed: 4
  domain_base: 20
  timeout_s: 400
radio:
  bytes_per_second: 10000
simulator:
  hub_visits: 2
objects:
  speedup: 0
  exchange: local_maps
local_maps:
  nodes: 40
  min_objects: 2
YAML
    rm -rf "$tmp/out"
    if ! timeout 450 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL rendezvous run exited non-zero"; cat "$tmp/stderr.txt"; tail -n 20 "$tmp"/out/robot*/*.log; exit 1
    fi
    python3 - "$tmp/out" <<'PY' || exit 1
import json, sys
out = sys.argv[1]
r = json.load(open(f"{out}/report.json"))
assert r["exchange"] == "local_maps", r["exchange"]
e = r["inter_robot_pose_edges"]
assert e["count"] > 0 and e["count"] == r["inter_robot_edges"], (e, r["inter_robot_edges"])
assert e["wrong"] == 0, e
for k in ["robot0", "robot1"]:
    m = json.load(open(f"{out}/{k}/mission.json"))
    assert m["exchange"] == "local_maps", m["exchange"]
    l = m["local_maps"]
    assert l["sent"] > 0 and l["samples_sent"] >= l["sent"], l
    assert 0 < l["max_sample_bytes"] <= 1400, l
    assert m["object_lists_sent"] == 0, m["object_lists_sent"]
    assert r["link_setup_bytes"]["objects"][k] >= l["bytes_sent"] * 0.5, (r["link_setup_bytes"], l)
    assert r["ate_m"][k] < 0.5, (k, r["ate_m"][k])
    assert r["ate_m"][k] <= 1.01 * r["ate_centralized_m"][k] + 0.001, (k, r["ate_m"], r["ate_centralized_m"])
n = json.load(open(f"{out}/robot0/mission.json"))["neighbours"]
assert n and n[0]["alignments_accepted"] > 0 and n[0]["candidates_kept"] > 0, n
print(f"ok: {e['count']} pose edges, none wrong (largest error {e['max_translation_error_m']:.3f} m); "
      f"local maps {[json.load(open(f'{out}/robot{k}/mission.json'))['local_maps'] for k in (0, 1)]}")
PY
    ;;
  mrclam)
    # Real recorded data (MR.CLAM 5a, 5 robots) through the player, mapper, radio and DGS over
    # DDS: distributed within 1 % of centralized, the team better than odometry.
    need_data "multi_robot/mrclam/mrclam5a.pyfg"
    exp="$(dirname "$0")/../bringup/experiments/mrclam_5robots.yaml"
    sed 's/domain_base: 40/domain_base: 45/' "$exp" > "$tmp/e.yaml"
    if ! timeout 900 "$bin" run "$tmp/e.yaml" --dataset "$data/multi_robot/mrclam" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL rendezvous run exited non-zero"; cat "$tmp/stderr.txt"; tail -n 20 "$tmp"/out/robot*/*.log; exit 1
    fi
    cat "$tmp/stdout.txt"
    for f in report.json report.html team_graph.g2o robot0.tum robot4.tum; do
      [ -s "$tmp/out/$f" ] || { echo "FAIL missing $f"; exit 1; }
    done
    grep -q "<polyline" "$tmp/out/report.html" || { echo "FAIL no trajectories in report.html"; exit 1; }
    python3 - "$tmp/out/report.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
robots = [f"robot{k}" for k in range(5)]
for k in ["ate_m", "ate_centralized_m", "ate_odometry_m", "ate_alone_m", "landmarks",
          "landmark_position_rmse_m", "summary", "teams", "processes"]:
    assert k in r, k
assert r["inter_robot_edges"] > 0, "no inter-robot constraint through landmark ids"
s = r["summary"]
assert s["ate_m"] <= 1.01 * s["ate_centralized_m"], s
# The team (one alignment per team) better than dead reckoning (one alignment per robot), over
# all poses.
assert s["ate_m"] < s["ate_odometry_m"], f"team ATE {s['ate_m']:.4f} m not below odometry {s['ate_odometry_m']:.4f} m"
# Aligned per robot like alone, the team's trajectories beat the robots alone (the team ATE
# proper does not yet: the robots' placement in the team frame costs more than it gains).
assert s["ate_per_robot_alignment_m"] < s["ate_alone_m"], s
for k in robots:
    for m in ["ate_m", "ate_centralized_m", "ate_odometry_m", "ate_alone_m"]:
        assert r[m][k] > 0, (m, k)
assert r["landmarks"]["landmarks_evaluated"] == 15, r["landmarks"]
# Each robot's own estimate of its noise model (the yaml's heading scale is auto).
for k in robots:
    ns = r["noise_scales"][k]
    assert ns["mode"] == "auto", ns
    assert ns["odometry_rotation_variance_scale"] > 0, ns
    assert "groups" in ns and "pooled" in ns, ns
print("noise scales:", {k: round(r["noise_scales"][k]["odometry_rotation_variance_scale"], 3) for k in robots})
print("ok: ATE", s, "landmark RMSE", r["landmark_position_rmse_m"])
PY
    ;;
  mrclam_strip_ids)
    # Sightings without landmark ids: each robot associates its own by distance, no
    # inter-robot constraint is made up, the landmarks are scored by the Hungarian method.
    need_data "multi_robot/mrclam/mrclam5a.pyfg"
    exp="$(dirname "$0")/../bringup/experiments/mrclam_5robots.yaml"
    sed 's/domain_base: 40/domain_base: 50/; s/strip_ids: false/strip_ids: true/' "$exp" > "$tmp/e.yaml"
    if ! timeout 600 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL rendezvous run exited non-zero"; cat "$tmp/stderr.txt"; exit 1
    fi
    python3 - "$tmp/out/report.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
assert r["strip_ids"] is True, r["strip_ids"]
assert r["inter_robot_edges"] == 0, r["inter_robot_edges"]
assert len(r["teams"]) == 5, r["teams"]
lm = r["landmarks"]
assert lm["landmarks_evaluated"] > 0 and lm["landmark_position_rmse_m"] < 1.0, lm
assert r["summary"]["ate_alone_m"] < r["summary"]["ate_odometry_m"], r["summary"]
print("ok: no ids:", r["summary"], "landmark RMSE", lm["landmark_position_rmse_m"])
PY
    ;;
  mrclam_em)
    # Sightings without landmark ids associated by SemanticSlam: EM (the experiment file) and
    # the hard Hungarian baseline, one run each; the reports score both against the true ids.
    need_data "multi_robot/mrclam/mrclam5a.pyfg"
    exp="$(dirname "$0")/../bringup/experiments/mrclam_5robots_em.yaml"
    cp "$exp" "$tmp/em.yaml"
    sed 's/domain_base: 85/domain_base: 70/; s/association: em/association: hard/' "$exp" > "$tmp/hard.yaml"
    for m in em hard; do
      if ! timeout 600 "$bin" run "$tmp/$m.yaml" --out "$tmp/$m" --quiet > "$tmp/stdout_$m.txt" 2> "$tmp/stderr_$m.txt"; then
        echo "FAIL rendezvous run ($m) exited non-zero"; cat "$tmp/stderr_$m.txt"; tail -n 20 "$tmp/$m"/robot*/*.log; exit 1
      fi
      tail -n 3 "$tmp/stdout_$m.txt"
    done
    python3 - "$tmp" <<'PY' || exit 1
import json, sys
r = {m: json.load(open(f"{sys.argv[1]}/{m}/report.json")) for m in ["em", "hard"]}
for m, x in r.items():
    assert x["association"] == m and x["strip_ids"] is True, (m, x["association"])
    lm = x["landmarks"]
    for k in ["count", "count_per_robot", "true_count", "matched", "position_rmse_m", "association_accuracy"]:
        assert k in lm, (m, k)
    a = lm["association_accuracy"]
    for k in ["within_robots", "within_robots_by_sightings", "across_robots", "sightings", "correct",
              "unassociated", "per_robot", "joins"]:
        assert k in a, (m, k)
    assert lm["true_count"] == 15, lm["true_count"]
    assert a["sightings"] == 1127, a["sightings"]
    assert 0 < a["within_robots"] <= 1, a
    assert lm["count"] > 0 and lm["position_rmse_m"] < 1.0, lm
    # No ids: no inter-robot joins, nothing to score across robots.
    assert a["joins"] == 0 and a["across_robots"] is None, a
    assert all(json.load(open(f"{sys.argv[1]}/{m}/robot{k}/mission.json"))["association"] == m for k in range(5))
em, hard = (r[m]["landmarks"] for m in ["em", "hard"])
# Measured on MR.CLAM 5a (clusters of 3-4 landmarks 0.2 m apart): the hard baseline associates
# more sightings right, EM's map has a landmark count nearer the truth (README).
assert hard["association_accuracy"]["within_robots"] >= em["association_accuracy"]["within_robots"] - 0.05, (em, hard)
assert abs(em["count"] - 15) <= abs(hard["count"] - 15) + 3, (em["count"], hard["count"])
print("ok: association within robots em %.4f, hard %.4f; landmarks em %d, hard %d (15 true)" % (
    em["association_accuracy"]["within_robots"], hard["association_accuracy"]["within_robots"],
    em["count"], hard["count"]))
PY
    ;;
  mrclam_measured)
    # Links from the log's own EDGE_RANGE times: the radios' link events follow the measured
    # ranges, teams form from them, distributed within 1 % of centralized.
    need_data "multi_robot/mrclam/mrclam5a.pyfg"
    exp="$(dirname "$0")/../bringup/experiments/mrclam_5robots.yaml"
    sed 's/domain_base: 40/domain_base: 55/; s/links: range/links: measured/' "$exp" > "$tmp/e.yaml"
    if ! timeout 900 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL rendezvous run exited non-zero"; cat "$tmp/stderr.txt"; exit 1
    fi
    python3 - "$tmp/out" <<'PY' || exit 1
import json, sys
out = sys.argv[1]
r = json.load(open(out + "/report.json"))
assert r["links"] == "measured", r["links"]
assert r["inter_robot_edges"] > 0, r["inter_robot_edges"]
channel = json.load(open(out + "/channel.json"))
assert channel["links"], "no scheduled links"
ups = sum(1 for k in range(5) for e in json.load(open(f"{out}/robot{k}/link_events.json"))["events"] if e["up"])
assert ups > 0, "no link came up"
s = r["summary"]
assert s["ate_m"] <= 1.01 * s["ate_centralized_m"], s
assert s["ate_m"] < s["ate_odometry_m"], s
print(f"ok: measured links ({len(channel['links'])} scheduled, {ups} up events), teams {[t['robots'] for t in r['teams']]}, ATE {s['ate_m']:.4f} m")
PY
    ;;
  mrclam_bad_input)
    # A malformed log stops the run before any process starts, naming its file and line.
    mkdir -p "$tmp/log"
    printf 'VERTEX_SE2 1.0 A0 0 0 0\nVERTEX_SE2 1.2 A1 0.1 0 0\nEDGE_SE2 1.2 A0 A1 0.1 0 0 0.01 0\n' > "$tmp/log/mine.pyfg"
    exp="$(dirname "$0")/../bringup/experiments/mrclam_5robots.yaml"
    timeout 60 "$bin" run "$exp" --dataset "$tmp/log" --out "$tmp/out" > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"
    code=$?
    [ "$code" = 2 ] || { echo "FAIL exit code $code, expected 2"; cat "$tmp/stderr.txt"; exit 1; }
    grep -q "mine.pyfg:3: short line" "$tmp/stderr.txt" || { echo "FAIL no file:line message"; cat "$tmp/stderr.txt"; exit 1; }
    echo "ok: $(cat "$tmp/stderr.txt")"
    ;;
  tum_cabinet)
    # Recorded RGB-D (fr3/cabinet split between two robots) through rgbd_player, object_discovery
    # (models and views), model_matcher, the radio and DGS over DDS: the object match gives the
    # robots' relative pose within 0.15 m / 5 deg of the ground truth (the benchmark's bound),
    # distributed equal to centralized, the team ATE (one alignment) below 0.15 m.
    need_data "rgbd/tum_fr3_cabinet/truth_cam_poses.txt"
    exp="$(dirname "$0")/../bringup/experiments/tum_cabinet_2robots.yaml"
    sed 's/domain_base: 60/domain_base: 65/' "$exp" > "$tmp/e.yaml"
    if ! timeout 900 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL rendezvous run exited non-zero"; cat "$tmp/stderr.txt"; tail -n 20 "$tmp"/out/robot*/*.log; exit 1
    fi
    cat "$tmp/stdout.txt"
    for f in report.json team_graph.g2o robot0.tum robot1.tum robot0/graph.g2o robot0/mission.json; do
      [ -s "$tmp/out/$f" ] || { echo "FAIL missing $f"; exit 1; }
    done
    python3 - "$tmp/out/report.json" "$tmp/out/robot0/mission.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
m = json.load(open(sys.argv[2]))
assert r["inter_robot_edges"] == 1, r["inter_robot_edges"]
rel = r["relative_pose"]["robot1"]
assert rel["connected"], rel
d, c = rel["distributed"], rel["centralized"]
assert d["error_m"] <= 0.15 and d["error_deg"] <= 5.0, d
assert abs(d["error_m"] - c["error_m"]) <= 0.01 * max(c["error_m"], 1e-3) + 1e-4, (d, c)
s = r["summary"]
assert s["ate_team_m"] <= 1.01 * s["ate_team_centralized_m"] + 1e-4, s
assert s["ate_team_m"] < 0.15, s
match = m["matches"][0]
assert match["matched"] and match["termination"] == "matched", match
assert m["peers"][0]["views_received"] == 10, m["peers"]
assert all(p["exit_code"] == 0 for p in r["processes"]), r["processes"]
print(f"ok: relative pose error {d['error_m']:.3f} m / {d['error_deg']:.2f} deg; team ATE {s['ate_team_m']:.3f} m")
PY
    ;;
  tum_no_truth)
    # A user's own keyframe folder without ground truth: links up all mission, the robots still
    # match and join; report.json says there was nothing to score against.
    need_data "rgbd/tum_fr3_cabinet/raw_imgs"
    mkdir -p "$tmp/seq"
    for d in raw_imgs depth_imgs filter_2d_obj_txts; do ln -s "$data/rgbd/tum_fr3_cabinet/$d" "$tmp/seq/$d"; done
    exp="$(dirname "$0")/../bringup/experiments/tum_cabinet_2robots.yaml"
    sed 's/domain_base: 60/domain_base: 75/' "$exp" > "$tmp/e.yaml"
    if ! timeout 900 "$bin" run "$tmp/e.yaml" --dataset "$tmp/seq" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL rendezvous run exited non-zero"; cat "$tmp/stderr.txt"; tail -n 20 "$tmp"/out/robot*/*.log; exit 1
    fi
    grep -q "no ground truth" "$tmp/stderr.txt" || { echo "FAIL no notice"; cat "$tmp/stderr.txt"; exit 1; }
    python3 - "$tmp/out/report.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
assert r["ground_truth"] is False, r["ground_truth"]
assert r["inter_robot_edges"] == 1, r["inter_robot_edges"]
rel = r["relative_pose"]["robot1"]
assert rel["connected"] and "T" in rel["distributed"] and "error_m" not in rel["distributed"], rel
assert "ate_m" not in r, "scored without ground truth"
print("ok: robot1 relative to robot0 at", rel["distributed"]["T"]["position"])
PY
    ;;
  tum_bad_input)
    # A sequence without its images stops the run before any process starts, naming the file.
    mkdir -p "$tmp/seq"
    printf '# timestamp filename\n1.0 rgb/1.png\n2.0 rgb/2.png\n' > "$tmp/seq/rgb.txt"
    printf '# timestamp filename\n1.0 depth/1.png\n2.0 depth/2.png\n' > "$tmp/seq/depth.txt"
    printf '1.0 0 0 0 0 0 0 1\n2.0 0.1 0 0 0 0 0 1\n' > "$tmp/seq/groundtruth.txt"
    exp="$(dirname "$0")/../bringup/experiments/tum_cabinet_2robots.yaml"
    timeout 60 "$bin" run "$exp" --dataset "$tmp/seq" --out "$tmp/out" > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"
    code=$?
    [ "$code" = 2 ] || { echo "FAIL exit code $code, expected 2"; cat "$tmp/stderr.txt"; exit 1; }
    grep -q "seq" "$tmp/stderr.txt" || { echo "FAIL no path in the message"; cat "$tmp/stderr.txt"; exit 1; }
    printf 'experiment:\n  name: x\n  dataset: rgbd/tum_fr3_cabinet\nrgbd:\n  robots: 0\n' > "$tmp/bad.yaml"
    timeout 60 "$bin" run "$tmp/bad.yaml" --out "$tmp/out" 2> "$tmp/err.txt"; code=$?
    [ "$code" = 2 ] && grep -q "rgbd.robots" "$tmp/err.txt" || { echo "FAIL rc $code:"; cat "$tmp/err.txt"; exit 1; }
    printf 'experiment:\n  name: x\n  dataset: rgbd/tum_fr3_cabinet\nrgbd: {}\nplayer:\n  first_frame: 3\n' > "$tmp/bad2.yaml"
    timeout 60 "$bin" run "$tmp/bad2.yaml" --out "$tmp/out" 2> "$tmp/err2.txt"; code=$?
    [ "$code" = 2 ] && grep -q "player.first_frame" "$tmp/err2.txt" || { echo "FAIL rc $code:"; cat "$tmp/err2.txt"; exit 1; }
    echo "ok: $(cat "$tmp/stderr.txt")"
    ;;
  objects_bad_config)
    printf 'experiment:
  name: x
  dataset: objects
simulator:
  camera:
    width: -3
' > "$tmp/bad.yaml"
    "$bin" run "$tmp/bad.yaml" --out "$tmp/out" 2> "$tmp/err.txt"; rc=$?
    [ $rc -eq 2 ] && grep -q "simulator.camera.width" "$tmp/err.txt" || { echo "FAIL rc $rc:"; cat "$tmp/err.txt"; exit 1; }
    printf 'experiment:
  name: x
  dataset: objects
mapper:
  gate: 3
' > "$tmp/bad2.yaml"
    "$bin" run "$tmp/bad2.yaml" --out "$tmp/out" 2> "$tmp/err2.txt"; rc=$?
    [ $rc -eq 2 ] && grep -q "mapper.gate" "$tmp/err2.txt" || { echo "FAIL rc $rc:"; cat "$tmp/err2.txt"; exit 1; }
    printf 'experiment:
  name: x
  dataset: objects
objects:
  speedup: -1
' > "$tmp/bad3.yaml"
    "$bin" run "$tmp/bad3.yaml" --out "$tmp/out" 2> "$tmp/err3.txt"; rc=$?
    [ $rc -eq 2 ] && grep -q "objects.speedup" "$tmp/err3.txt" || { echo "FAIL rc $rc:"; cat "$tmp/err3.txt"; exit 1; }
    printf 'experiment:
  name: x
  dataset: objects
objects:
  exchange: voxels
' > "$tmp/bad4.yaml"
    "$bin" run "$tmp/bad4.yaml" --out "$tmp/out" 2> "$tmp/err4.txt"; rc=$?
    [ $rc -eq 2 ] && grep -q "objects.exchange" "$tmp/err4.txt" || { echo "FAIL rc $rc:"; cat "$tmp/err4.txt"; exit 1; }
    echo "ok: malformed object experiments name the field"
    ;;
  *) echo "unknown case $case_name"; exit 2 ;;
esac
exit 0

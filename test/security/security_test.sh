#!/usr/bin/env bash
# DDS Security end to end (experiment.security), inside the private network namespace.
# usage: security_test.sh CASE DOMAIN_BASE   (CASE: team | bad_files | condensed)
#   team       distributed-mapper's 2-robot grid by DGS over DDS, UDP only, with a raw capture
#              of loopback: (a) unsecured, with a member probe pair on another domain;
#              (b) unsecured with an intruder on the team domain (the control: it matches the
#              team's readers and reads its iterates); (c) secured, with an intruder holding a
#              certificate of another CA and one without security, and a secured member pair.
#              (c) must give (a)'s result, the intruders must match and receive nothing, and the
#              markers seen on the wire in (a) (partition and topic names, an object list's
#              doubles) must not appear in (c); (d) secured without intruders, for the overhead:
#              prints the bytes per domain and the time of (a) and (d).
#   condensed  the condensed 4-robot grid secured with security_rtps_protection: NONE gives the
#              in-process result (ENCRYPT is refused up front: Fast DDS 2.9.1 aborts on it).
#   bad_files  missing, unsigned and foreign-signed security files: the process exits 1 and
#              names the file; a bad experiment.security value names the field.
# Exit 77: skipped (dataset missing outside CI, or not root for the raw capture).
set -u
bin="${RENDEZVOUS_BIN:?}"
container="${RENDEZVOUS_CONTAINER:?}"
probe="${SECURITY_PROBE:?}"
capture="${WIRE_CAPTURE:?}"
certs="${MAKE_CERTIFICATES:?}"
qos_source="${RENDEZVOUS_QOS_SOURCE:?}"
data="${RENDEZVOUS_DATA:-${RENDEZVOUS_DATA_DEFAULT:-../shared/data}}"
export RENDEZVOUS_DATA="$data"
case_name=$1
base=$2
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null; done
  wait 2> /dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT

need_data() {
  if [ ! -e "$data/$1" ]; then
    if [ "${CI:-}" = "true" ]; then echo "FAIL dataset missing under CI: $data/$1"; exit 1; fi
    echo "skip: dataset missing at $data/$1 (set RENDEZVOUS_DATA)"; exit 77
  fi
}

# The QoS file without shared memory: every byte crosses loopback UDP, where the capture sees it.
udp_qos() {
  sed '/<userTransports>/,/<\/userTransports>/{/rendezvous_shm/d}' "$qos_source" > "$tmp/udp_qos.xml"
  if grep -A3 '<userTransports>' "$tmp/udp_qos.xml" | grep -q rendezvous_shm; then
    echo "FAIL could not strip SHM from $qos_source"; exit 1
  fi
  export RENDEZVOUS_QOS_FILE="$tmp/udp_qos.xml"
}

marker_double=1234.5678125

# run_case NAME SECURITY(true|false) INTRUDERS(none|plain|all): one run of the 2-robot team with
# the capture and the probes around it. Leaves $tmp/NAME/{out, capture.json, *.json}.
run_case() {
  local name=$1 secured=$2 intruders=$3 dir="$tmp/$1"
  mkdir -p "$dir"
  cat > "$dir/e.yaml" << YAML
experiment:
  name: sec_marker_dm2
  dataset: multi_robot/distributed_mapper/example_2robots
  domain_base: $base
  timeout_s: 240
  security: $secured
radio:
  # Links up after 3 s in every run: on an idle machine the team is done in about a second,
  # before the intruder of the control run has matched its endpoints.
  rendezvous:
    - {start_s: 3, end_s: 1000000}
optimizer:
  method: dgs
YAML
  local team_domain=$((base + 100)) member_domain=$((base + 101)) member_security=()
  if [ "$secured" = "true" ]; then
    # The runner keeps an existing CA and certificates (make_certificates.sh is idempotent), so
    # the member probes hold the team's own identities.
    bash "$certs" "$dir/out/security" 0 1 > "$dir/certs.log" || { echo "FAIL make_certificates"; cat "$dir/certs.log"; exit 1; }
    member_security=(--security "$dir/out/security")
  fi
  # This run's domains only: other tests may run DGS teams on the same loopback meanwhile.
  "$capture" --report "$dir/capture.json" --ready "$dir/capture.ready" \
    --domain "$base" --domain "$((base + 1))" --domain "$((base + 100))" --domain "$member_domain" \
    --marker sec_marker_dm2 --marker rt/rendezvous/dgs_iterate --marker rendezvous_robot \
    --marker-double "$marker_double" 2> "$dir/capture.log" &
  local capture_pid=$!
  pids+=("$capture_pid")
  for _ in $(seq 100); do [ -e "$dir/capture.ready" ] && break; sleep 0.1; done
  [ -e "$dir/capture.ready" ] || { echo "FAIL wire_capture did not start"; cat "$dir/capture.log"; exit 1; }
  local probe_pids=()
  "$probe" --udp --domain "$member_domain" --robot 0 --as 0 "${member_security[@]}" \
    --seconds 300 --report "$dir/member0.json" > /dev/null 2> "$dir/member0.log" &
  probe_pids+=($!)
  "$probe" --udp --domain "$member_domain" --robot 1 --as 1 "${member_security[@]}" \
    --seconds 300 --report "$dir/member1.json" > /dev/null 2> "$dir/member1.log" &
  probe_pids+=($!)
  if [ "$intruders" != "none" ]; then
    "$probe" --udp --domain "$team_domain" --as 0 --seconds 300 --report "$dir/intruder_plain.json" \
      > /dev/null 2> "$dir/intruder_plain.log" &
    probe_pids+=($!)
  fi
  if [ "$intruders" = "all" ]; then
    # Another CA's certificate with a team robot's subject name, and that CA's own signed
    # governance and permissions.
    bash "$certs" "$tmp/rogue" 0 > "$dir/rogue.log" || { echo "FAIL make_certificates (rogue)"; exit 1; }
    "$probe" --udp --domain "$team_domain" --security "$tmp/rogue" --robot 0 --as 0 --seconds 300 \
      --report "$dir/intruder_rogue.json" > /dev/null 2> "$dir/intruder_rogue.log" &
    probe_pids+=($!)
  fi
  pids+=("${probe_pids[@]}")
  local t0 t1
  t0=$(date +%s.%N)
  if ! timeout 300 "$bin" run "$dir/e.yaml" --out "$dir/out" --quiet > "$dir/stdout.txt" 2> "$dir/stderr.txt"; then
    echo "FAIL rendezvous run ($name) exited non-zero"; cat "$dir/stderr.txt"; tail -n 20 "$dir"/out/robot*/*.log
    exit 1
  fi
  t1=$(date +%s.%N)
  echo "$t0 $t1" > "$dir/times.txt"
  # The member probes have had the whole run to meet; a last second for their samples.
  sleep 1
  for p in "${probe_pids[@]}"; do kill -TERM "$p" 2> /dev/null; done
  for p in "${probe_pids[@]}"; do wait "$p" || { echo "FAIL a probe of $name failed"; cat "$dir"/*.log; exit 1; }; done
  kill -TERM "$capture_pid"
  wait "$capture_pid" || { echo "FAIL wire_capture"; cat "$dir/capture.log"; exit 1; }
}

case "$case_name" in
  team)
    need_data multi_robot/distributed_mapper/example_2robots
    if [ "$(id -u)" -ne 0 ]; then echo "skip: the raw capture needs root (CAP_NET_RAW)"; exit 77; fi
    udp_qos
    run_case plain false none
    run_case plain_intruder false plain
    run_case secured true all
    run_case secured_clean true none
    python3 - "$tmp" "$base" "$marker_double" << 'PY'
import json, sys
tmp, base, marker = sys.argv[1], int(sys.argv[2]), sys.argv[3]
team, member = str(base + 100), str(base + 101)
def load(case, name): return json.load(open(f"{tmp}/{case}/{name}"))
def times(case): t0, t1 = map(float, open(f"{tmp}/{case}/times.txt").read().split()); return t1 - t0
plain, secured = load("plain", "out/report.json"), load("secured", "out/report.json")
for case, r in [("plain", plain), ("secured", secured)]:
    d = abs(r["cost_relative_difference"])
    print(f"{case}: cost {r['cost']:.12g} (in process {r['in_process_cost']:.12g}, relative difference {d:.2e}), "
          f"iterations {r['iterations']}, {r['messages']} messages, wall {r['wall_time_s']:.2f} s")
    assert r["converged"] is True, case
    assert d < 1e-6, (case, d)
    assert all(p["exit_code"] == 0 for p in r["processes"]), r["processes"]
# (1) The secured team reaches the unsecured team's result.
assert plain["security"] is False and secured["security"] is True, (plain["security"], secured["security"])
rel = abs(secured["cost"] - plain["cost"]) / plain["cost"]
print(f"secured vs unsecured cost: relative difference {rel:.2e}")
assert rel < 1e-9, rel
assert secured["iterations"] == plain["iterations"], (secured["iterations"], plain["iterations"])
# (2) The control: without security an intruder on the team domain matches the team's readers
# and reads its iterates. With security neither intruder matches or reads anything.
ctl = load("plain_intruder", "intruder_plain.json")
print(f"unsecured team, intruder: {ctl}")
assert ctl["matched_readers"]["dgs_iterate"] > 0 and ctl["iterates_received"] > 0, ctl
for name in ["intruder_plain", "intruder_rogue"]:
    i = load("secured", f"{name}.json")
    print(f"secured team, {name}: {i}")
    assert i["samples_sent"] > 0, i
    assert i["matched_readers"] == {"dgs_iterate": 0, "object_map": 0}, i
    assert i["matched_writers"] == {"dgs_iterate": 0, "object_map": 0}, i
    assert i["iterates_received"] == 0 and i["object_lists_received"] == 0, i
# The member pairs exchanged the marker object lists in both runs.
for case in ["plain", "secured"]:
    for m in ["member0", "member1"]:
        p = load(case, f"{m}.json")
        assert p["marker_lists_received"] > 0, (case, m, p)
# (3) On the wire: the markers are in the clear without security, absent with it.
cp, cs = load("plain", "capture.json"), load("secured", "capture.json")
print(f"capture unsecured: {cp['markers']}")
print(f"capture secured:   {cs['markers']}")
dm = f"double:{float(marker):.17g}"
for m in ["sec_marker_dm2", "rt/rendezvous/dgs_iterate", dm]:
    assert cp["markers"][m] > 0, ("unsecured run lacks", m, cp["markers"])
    assert cs["markers"][m] == 0, ("secured run shows", m, cs["markers"])
assert cs["rtps_datagrams"] > 0 and cp["rtps_datagrams"] > 0
# The capture does see the secured team: its participant announcements (SPDP) stay in the clear.
assert cs["markers"]["rendezvous_robot"] > 0, cs["markers"]
# Overhead, same test run: (a) unsecured vs (d) secured, both without intruders. Bytes are UDP
# payloads per DDS domain of the destination port; the member pair ran for the whole run, so
# its bytes are per second.
cc, clean = load("secured_clean", "capture.json"), load("secured_clean", "out/report.json")
assert abs(clean["cost"] - plain["cost"]) / plain["cost"] < 1e-9, clean["cost"]
def dom(c, d): return c["domains"].get(str(d), {"bytes": 0, "datagrams": 0})
robots = [base, base + 1]
for label, ds in [("robot domains " + "+".join(map(str, robots)), robots), ("team domain " + team, [int(team)])]:
    a = sum(dom(cp, d)["bytes"] for d in ds); na = sum(dom(cp, d)["datagrams"] for d in ds)
    b = sum(dom(cc, d)["bytes"] for d in ds); nb = sum(dom(cc, d)["datagrams"] for d in ds)
    print(f"overhead {label}: unsecured {a} bytes in {na} datagrams, secured {b} bytes in {nb} datagrams "
          f"({b / max(a, 1):.2f}x)")
ta, tb = times("plain"), times("secured_clean")
a, b = dom(cp, member)["bytes"] / ta, dom(cc, member)["bytes"] / tb
print(f"overhead member pair domain {member} (each probe writes 110 samples/s): unsecured {a:.0f} bytes/s, "
      f"secured {b:.0f} bytes/s ({b / max(a, 1):.2f}x)")
print(f"overhead time: rendezvous run unsecured {ta:.2f} s (team wall {plain['wall_time_s']:.2f} s), "
      f"secured {tb:.2f} s (team wall {clean['wall_time_s']:.2f} s); with intruders {times('secured'):.2f} s")
print("security_team: ok")
PY
    ;;
  bad_files)
    bash "$certs" "$tmp/team" 0 1 > /dev/null || { echo "FAIL make_certificates"; exit 1; }
    bash "$certs" "$tmp/rogue" 0 > /dev/null || { echo "FAIL make_certificates (rogue)"; exit 1; }
    # The control: the valid files give a working secured participant.
    if ! timeout 60 "$probe" --domain "$((base + 100))" --security "$tmp/team" --robot 0 --seconds 0.5 \
      --report "$tmp/valid.json" > "$tmp/valid.log" 2>&1; then
      echo "FAIL a participant with the valid files failed:"; cat "$tmp/valid.log"; exit 1
    fi
    # expect_failure NAME TEXT DIR: a container with --security DIR exits 1 naming TEXT.
    expect_failure() {
      local out
      out=$(timeout 60 "$container" --robot 0 --domain "$((base + 100))" --components clock \
        --security "$3" --status-period 0 --out "$tmp/o" 2>&1)
      local rc=$?
      if [ $rc -ne 1 ]; then echo "FAIL $1: exit code $rc, expected 1: $out"; exit 1; fi
      if ! grep -qF -- "$2" <<< "$out"; then echo "FAIL $1: message does not name $2: $out"; exit 1; fi
      echo "$1: $out"
    }
    cp -r "$tmp/team" "$tmp/missing" && rm "$tmp/missing/robot0/key.pem"
    expect_failure missing_key "$tmp/missing/robot0/key.pem" "$tmp/missing"
    cp -r "$tmp/team" "$tmp/unsigned" && cp "$tmp/unsigned/governance.xml" "$tmp/unsigned/governance.p7s"
    expect_failure unsigned_governance "$tmp/unsigned/governance.p7s: security.governance is not an S/MIME" "$tmp/unsigned"
    cp -r "$tmp/team" "$tmp/foreign" && cp "$tmp/rogue/permissions.p7s" "$tmp/foreign/permissions.p7s"
    expect_failure foreign_permissions "$tmp/foreign/permissions.p7s: security.permissions: the signature does not verify against security.permissions_ca" "$tmp/foreign"
    cp -r "$tmp/team" "$tmp/foreign_cert" && cp "$tmp/rogue/robot0/cert.pem" "$tmp/foreign_cert/robot0/cert.pem"
    expect_failure foreign_certificate "$tmp/foreign_cert/robot0/cert.pem: security.identity_certificate does not verify against security.identity_ca" "$tmp/foreign_cert"
    cp -r "$tmp/team" "$tmp/wrong_key" && cp "$tmp/team/robot1/key.pem" "$tmp/wrong_key/robot0/key.pem"
    expect_failure wrong_key "$tmp/wrong_key/robot0/key.pem: security.private_key does not belong to" "$tmp/wrong_key"
    # A document that verifies but that Fast DDS still refuses (here: permissions without the
    # robot's grant) fails with Fast DDS's own refusal, naming the files.
    bash "$certs" "$tmp/no_grant" 0 > /dev/null && bash "$certs" "$tmp/no_grant" 1 > /dev/null
    expect_failure no_grant "Fast DDS refused the DDS Security files" "$tmp/no_grant"
    # The experiment setting: a bad value names the field, exit 2.
    printf 'experiment:\n  name: bad\n  security: maybe\n' > "$tmp/bad.yaml"
    out=$("$bin" run "$tmp/bad.yaml" --out "$tmp/bad_out" 2>&1)
    rc=$?
    if [ $rc -ne 2 ] || ! grep -q "security" <<< "$out"; then echo "FAIL bad experiment.security: rc $rc: $out"; exit 1; fi
    echo "bad_setting: $out"
    printf 'experiment:\n  name: bad\n  security: true\noptimizer:\n  method: condensed\n' > "$tmp/bad2.yaml"
    out=$("$bin" run "$tmp/bad2.yaml" --out "$tmp/bad_out" 2>&1)
    rc=$?
    if [ $rc -ne 2 ] || ! grep -q "security_rtps_protection" <<< "$out"; then echo "FAIL condensed + ENCRYPT: rc $rc: $out"; exit 1; fi
    echo "condensed_encrypt: $out"
    echo "security_bad_files: ok"
    ;;
  condensed)
    exp="$(dirname "$0")/../../bringup/experiments/condensed_grid_4robots.yaml"
    sed "s/^experiment:/experiment:\n  security: true\n  security_rtps_protection: NONE/; s/domain_base: .*/domain_base: $base/" \
      "$exp" > "$tmp/e.yaml"
    grep -q "domain_base: $base" "$tmp/e.yaml" || printf '  domain_base: %s\n' "$base" >> "$tmp/e.yaml"
    if ! timeout 300 "$bin" run "$tmp/e.yaml" --out "$tmp/out" --quiet > "$tmp/stdout.txt" 2> "$tmp/stderr.txt"; then
      echo "FAIL secured condensed run"; cat "$tmp/stderr.txt"; tail -n 5 "$tmp"/out/robot*/*.log; exit 1
    fi
    grep -q "rtps_protection_kind>NONE" "$tmp/out/security/governance.xml" || { echo "FAIL governance not NONE"; exit 1; }
    python3 - "$tmp/out/report.json" << 'PY'
import json, sys
r = json.load(open(sys.argv[1]))
d = abs(r["cost_relative_difference"])
print(f"secured condensed: cost {r['cost']:.12g}, in process {r['in_process_cost']:.12g}, relative difference {d:.2e}, "
      f"{r['messages']} messages, largest {r['max_message_bytes']} bytes")
assert r["security"] is True
assert d < 1e-9, d
assert all(p["exit_code"] == 0 for p in r["processes"]), r["processes"]
PY
    ;;
  *)
    echo "unknown case $case_name"; exit 2 ;;
esac

#!/usr/bin/env bash
# End-to-end checks of the rendezvous CLI: help, reports, bad input exits 2 naming file:line.
set -u
bin="${RENDEZVOUS_BIN:?}"
data="${RENDEZVOUS_DATA:-${RENDEZVOUS_DATA_DEFAULT:-../shared/data}}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() {  # check NAME COMMAND...
  local name=$1; shift
  if "$@"; then pass=$((pass + 1)); echo "ok   $name"; else fail=$((fail + 1)); echo "FAIL $name"; fi
}

check "top-level --help" bash -c "'$bin' --help | grep -q 'usage: rendezvous'"
for c in optimize demo generate-grid run discover catalogue; do
  check "$c --help" bash -c "'$bin' $c --help | grep -q 'usage: rendezvous $c'"
done
check "top-level --help lists the commands of rendezvous_full" bash -c \
  "'$bin' --help | grep -q '^  run ' && '$bin' --help | grep -q '^  discover '"
# The solver commands start without PCL, OpenCV, VTK, OctoMap or Fast DDS (src/main.cpp).
check "rendezvous maps no PCL, OpenCV, VTK, OctoMap or Fast DDS" bash -c \
  "! ldd '$bin' | grep -E -q 'libpcl|libopencv|libvtk|liboctomap|libfastrtps'"
check "rendezvous_full is next to rendezvous" test -x "$(dirname "$bin")/rendezvous_full"

printf 'VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 0 1 nan 0 0 1 0 0 1 0 1\n' > "$tmp/bad.g2o"
"$bin" optimize "$tmp/bad.g2o" --quiet 2> "$tmp/err.txt"; rc=$?
check "malformed input exits 2" test "$rc" -eq 2
check "error names file and line" grep -q "bad.g2o:4" "$tmp/err.txt"
: > "$tmp/empty.g2o"
"$bin" optimize "$tmp/empty.g2o" --quiet 2> "$tmp/err_empty.txt"; rc=$?
check "an empty graph file exits 2" bash -c "test $rc -eq 2 && grep -q 'empty.g2o:1: .*empty graph' '$tmp/err_empty.txt'"

"$bin" optimize "$tmp/bad.g2o" --bogus 2> "$tmp/err2.txt"; rc=$?
check "unknown flag exits 2" test "$rc" -eq 2
check "unknown flag is named" grep -q -- "--bogus" "$tmp/err2.txt"

"$bin" generate-grid --robots 3 --side 3 --out "$tmp/grid" > /dev/null
check "generate-grid writes per-robot files" test -f "$tmp/grid/2.g2o"
"$bin" optimize "$tmp/grid" --report "$tmp/grid.json" --output "$tmp/grid_out.g2o" --quiet > /dev/null
check "optimize a per-robot folder" test -s "$tmp/grid_out.g2o"
check "report has the required fields" python3 - "$tmp/grid.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
need = ["method", "robots", "poses", "edges", "cost", "iterations", "wall_time_s", "converged"]
missing = [k for k in need if k not in r]
assert not missing, missing
assert r["robots"] == 3 and r["poses"] == 81 and r["converged"] is True, r
c = r["certificate"]
assert r["certified"] is True and 0 <= r["suboptimality_bound"] < 1e-6 * max(r["cost"], 1), r
assert c["min_eigenvalue"] >= -c["eta"] and c["lanczos_iterations"] > 0 and c["time_s"] >= 0, c
PY
"$bin" optimize "$tmp/grid" --no-certify --report "$tmp/grid_nocert.json" --quiet > /dev/null
check "--no-certify leaves the certificate out" python3 - "$tmp/grid_nocert.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert "certified" not in r and "certificate" not in r and r["converged"] is True, r
PY

"$bin" optimize "$tmp/grid" --method dgs --report "$tmp/dgs.json" --quiet > /dev/null
check "dgs report has iterations, messages and bytes" python3 - "$tmp/dgs.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["method"] == "dgs" and set(r["iterations"]) >= {"rotation", "pose", "refine"}, r
assert r["messages"] > 0 and r["bytes_sent"]["total"] >= r["payload_min_bytes"] > 0, r
assert len(r["bytes_sent"]["robots"]) == 3, r
PY
"$bin" optimize "$tmp/grid" --method condensed --report "$tmp/condensed.json" --quiet > /dev/null
"$bin" optimize "$tmp/grid" --method condensed-ideal --report "$tmp/ideal.json" --quiet > /dev/null
check "condensed report: messages within 1400 bytes, fewer bytes than whole graphs, merge" \
  python3 - "$tmp/condensed.json" "$tmp/ideal.json" "$tmp/grid.json" <<'PY'
import json, sys
c, i, central = (json.load(open(p)) for p in sys.argv[1:4])
for k in ["cost", "max_message_bytes", "messages", "bytes_sent", "timeline", "merged_cost"]:
    assert k in c, k
assert c["method"] == "condensed" and i["method"] == "condensed-ideal"
assert 0 < c["max_message_bytes"] <= 1400, c["max_message_bytes"]
assert c["bytes_sent"]["total"] < i["bytes_sent"]["total"], (c["bytes_sent"], i["bytes_sent"])
assert sum(c["bytes_sent"]["links"].values()) == c["bytes_sent"]["total"]
assert c["cost"] >= central["cost"] * (1 - 1e-9)
assert abs(c["merged_cost"] - central["cost"]) <= 1e-6 * central["cost"], (c["merged_cost"], central["cost"])
PY
"$bin" optimize "$tmp/grid" --method condensed --steps 0 --quiet 2> "$tmp/err5.txt"; rc=$?
check "bad --steps exits non-zero naming the option" bash -c "test $rc -ne 0 && grep -q steps '$tmp/err5.txt'"
"$bin" optimize "$tmp/grid" --method dgs --sor 3 --quiet 2> "$tmp/err3.txt"; rc=$?
check "bad --sor exits 2 naming the field" bash -c "test $rc -eq 2 && grep -q sor_gamma '$tmp/err3.txt'"

# Outlier loop closures: --robust values, a bad one, and a clean graph keeps every edge.
"$bin" optimize "$tmp/grid" --robust pcm-gnc --quiet 2> "$tmp/err6.txt"; rc=$?
check "bad --robust exits 2 naming the flag and the values" \
  bash -c "test $rc -eq 2 && grep -q -- '--robust: unknown robust mode .pcm-gnc. (expected none, pcm, gnc or pcm+gnc)' '$tmp/err6.txt'"
"$bin" optimize "$tmp/grid" --method condensed --robust gnc --quiet 2> "$tmp/err7.txt"; rc=$?
check "--robust with condensed exits 2" bash -c "test $rc -eq 2 && grep -q -- '--robust' '$tmp/err7.txt'"
for mode in none pcm gnc pcm+gnc; do
  for m in centralized dgs-refine; do
    "$bin" optimize "$tmp/grid" --method $m --robust $mode --report "$tmp/robust_${m}_$mode.json" --quiet > /dev/null
  done
done
check "--robust on a clean graph keeps every edge and the optimum" python3 - "$tmp" <<'PY'
import json, sys
d = sys.argv[1]
for m in ["centralized", "dgs-refine"]:
    base = json.load(open(f"{d}/robust_{m}_none.json"))
    assert base["robust"] == "none", base.get("robust")
    for mode in ["pcm", "gnc", "pcm+gnc"]:
        r = json.load(open(f"{d}/robust_{m}_{mode}.json"))
        assert r["robust"] == mode and r["rejected_edges"] == [] and r["rejected_count"] == 0, (m, mode, r)
        assert all(p["count"] == 0 for p in r["rejected_edges_per_robot_pair"]), r
        assert any(p["robots"][0] != p["robots"][1] for p in r["rejected_edges_per_robot_pair"]), r
        assert abs(r["cost"] - base["cost"]) <= 1e-6 * base["cost"], (m, mode, r["cost"], base["cost"])
        assert ("pcm" in r) == ("pcm" in mode) and ("gnc" in r) == ("gnc" in mode), r.keys()
PY

# The object catalogue: the same files on every run (a pure function of the world's classes).
check "catalogue --help" bash -c "'$bin' catalogue --help | grep -q 'usage: rendezvous catalogue'"
"$bin" catalogue --out "$tmp/catalogue" --quiet
"$bin" catalogue --out "$tmp/catalogue2" --quiet
check "catalogue lists the built-in classes" grep -q "name: cabinet" "$tmp/catalogue/catalogue.yaml"
check "catalogue is the same on every run" diff -r "$tmp/catalogue" "$tmp/catalogue2"
printf 'simulator:\n  classes:\n    - name: chair\n    - name: sofa\n' > "$tmp/bad_classes.yaml"
"$bin" catalogue --out "$tmp/bad_catalogue" --experiment "$tmp/bad_classes.yaml" 2> "$tmp/err4.txt"; rc=$?
check "catalogue of a bad experiment exits 2 naming file:line" \
  bash -c "test $rc -eq 2 && grep -q 'bad_classes.yaml:4' '$tmp/err4.txt'"

if [ -f "$data/pose_graphs/tinyGrid3D.g2o" ]; then
  "$bin" optimize "$data/pose_graphs/tinyGrid3D.g2o" --robots 3 --report "$tmp/tiny.json" --quiet > /dev/null
  check "tinyGrid3D reaches F*" python3 -c "
import json; r = json.load(open('$tmp/tiny.json'))
assert abs(r['cost'] - 18.51936646) / 18.51936646 < 1e-6 and r['robots'] == 3, r"
elif [ "${CI:-}" = "true" ]; then
  echo "FAIL dataset missing under CI: $data"; fail=$((fail + 1))
else
  echo "skip tinyGrid3D: dataset missing at $data"; skipped=1
fi

outliers="$data/multi_robot/outliers/grid1000_10p_outliers/measurements.g2o"
if [ -f "$outliers" ]; then
  "$bin" optimize "$outliers" --robots 10 --robust pcm+gnc --report "$tmp/outliers.json" --quiet > /dev/null
  check "--robust pcm+gnc lists rejected g2o id pairs and counts per robot pair" python3 - "$tmp/outliers.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["robust"] == "pcm+gnc" and r["converged"] is True, r
rej = r["rejected_edges"]
assert 45 <= len(rej) <= 60 and all(len(e) == 2 and 0 <= e[0] < 1000 and 0 <= e[1] < 1000 for e in rej), rej
assert all(abs(a - b) != 1 for a, b in rej), "odometry rejected"
pairs = r["rejected_edges_per_robot_pair"]
assert sum(p["count"] for p in pairs) == len(rej) == r["rejected_count"], pairs
assert r["edges"] == 1488 - len(rej), r["edges"]
PY
  # The default: pcm+gnc on a team's graph (the same rejections as asked for), none on one robot.
  "$bin" optimize "$outliers" --robots 10 --report "$tmp/outliers_default.json" --quiet > /dev/null
  "$bin" optimize "$outliers" --report "$tmp/outliers_single.json" --quiet > /dev/null
  check "pcm+gnc is the default for a team's graph, not for a single robot's" python3 - "$tmp" <<'PY'
import json, sys
d = sys.argv[1]
a, b = json.load(open(f"{d}/outliers.json")), json.load(open(f"{d}/outliers_default.json"))
assert b["robust"] == "pcm+gnc" and b["robust_edges"] == "all", b["robust"]
assert b["rejected_edges"] == a["rejected_edges"] and abs(b["cost"] - a["cost"]) <= 1e-9 * a["cost"]
s = json.load(open(f"{d}/outliers_single.json"))
assert s["robust"] == "none" and s["rejected_count"] == 0 and s["edges"] == 1488, s["robust"]
PY
  "$bin" optimize "$outliers" --robots 10 --robust-edges some --quiet 2> "$tmp/err8.txt"; rc=$?
  check "bad --robust-edges exits 2 naming the flag" bash -c "test $rc -eq 2 && grep -q -- '--robust-edges' '$tmp/err8.txt'"
elif [ "${CI:-}" = "true" ]; then
  echo "FAIL dataset missing under CI: $outliers"; fail=$((fail + 1))
else
  echo "skip outlier graph: dataset missing at $outliers"; skipped=1
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ] || exit 1
# A part that could not run makes the whole test a skip (ctest SKIP_RETURN_CODE), not a pass.
[ "${skipped:-0}" -eq 0 ] || exit 77

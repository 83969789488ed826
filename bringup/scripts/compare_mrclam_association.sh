#!/usr/bin/env bash
# MR.CLAM 5a without landmark ids over DDS, once per association method (nearest, em, hard) from
# bringup/experiments/mrclam_5robots_em.yaml, then a table of their scores from report.json:
# association accuracy within and across robots, landmark count, RMSE and ATE.
# usage: compare_mrclam_association.sh OUT_DIR [METHOD...]   (inside a private network
# namespace; RENDEZVOUS_DATA set; rendezvous from ./install/bin or RENDEZVOUS_BIN)
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
bin="${RENDEZVOUS_BIN:-$here/install/bin/rendezvous}"
out="${1:?usage: compare_mrclam_association.sh OUT_DIR [METHOD...]}"
shift
methods=("$@")
[ ${#methods[@]} -gt 0 ] || methods=(nearest em hard)
exp="$here/bringup/experiments/mrclam_5robots_em.yaml"
mkdir -p "$out"
for m in "${methods[@]}"; do
  sed "s/association: em/association: $m/; s/name: mrclam_5robots_em/name: mrclam_5robots_$m/" \
    "$exp" > "$out/$m.yaml"
  echo "== $m"
  "$bin" run "$out/$m.yaml" --out "$out/$m" --quiet | tail -n 3
done
python3 - "$out" "${methods[@]}" <<'PY'
import json, sys
out, methods = sys.argv[1], sys.argv[2:]
print(f"{'method':8} {'within':>8} {'across':>8} {'count':>6} {'true':>5} {'RMSE m':>8} {'ATE m':>8} {'ATE alone m':>11}")
for m in methods:
    r = json.load(open(f"{out}/{m}/report.json"))
    lm, a, s = r["landmarks"], r["landmarks"]["association_accuracy"], r["summary"]
    f = lambda x: "-" if x is None else f"{x:.4f}"
    print(f"{m:8} {f(a['within_robots']):>8} {f(a['across_robots']):>8} {lm['count']:>6} {lm['true_count']:>5} "
          f"{f(lm['position_rmse_m']):>8} {s['ate_m']:>8.4f} {s['ate_alone_m']:>11.4f}")
PY

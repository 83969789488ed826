#!/usr/bin/env python3
"""Object-SLAM benchmark: the README's main job (bringup/experiments/objects_4robots.yaml) over
DDS on several simulator seeds, and the numbers the thesis reports for objects as landmarks.

For each seed it runs `rendezvous run` (real processes: one object_mapper container and one
radio per robot, then the DGS team) and prints, per robot and overall:
  - memory of the object-level map against the point-cloud map of the same run (the thesis:
    1.2-2.1 GB of point clouds against about 1.9 MB of objects, ~3 orders of magnitude);
  - bytes to establish the inter-robot links, measured at the radios in both modes of the same
    seed (objects.exchange: objects, then point_clouds: each robot sends its 5 cm voxel map in
    1400-byte chunks over the same 10 kB/s links instead of object lists): payload that crossed,
    wire bytes (UDP payloads of the radios' team participants while the links were up: RTPS
    headers, heartbeats, acknacks, resends, discovery) and link set-up seconds per robot pair
    (the thesis: 14-19 MB of clouds against 0.12-0.22 kB of objects, ~4-5 orders of magnitude);
  - ATE of the distributed estimate against the centralized solve of the same graph (the
    baseline, measured in the same run; target within 5 %);
  - object position RMSE against ground truth and the inter-robot constraints found;
  - `rendezvous_check_map` on map.bt (OctoMap's own reader against the ground truth).
python3 stdlib only. Exit code 0 when every run succeeded and met the 5 % ATE target, 1
otherwise, 2 bad usage.
"""

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default=None, help="folder with rendezvous and rendezvous_check_map (default: install/bin)")
    ap.add_argument("--seeds", default="1,2,3", help="comma-separated simulator seeds (default 1,2,3)")
    ap.add_argument("--out", default="out/bench_objects", help="output folder (one subfolder per seed)")
    ap.add_argument("--experiment", default=None, help="experiment file (default: bringup/experiments/objects_4robots.yaml)")
    ap.add_argument("--modes", default="objects,point_clouds",
                    help="objects.exchange modes to run per seed (default objects,point_clouds)")
    ap.add_argument("--domain-base", type=int, default=None, help="override experiment.domain_base")
    args = ap.parse_args()
    root = Path(__file__).resolve().parents[2]
    bindir = Path(args.bin) if args.bin else root / "install" / "bin"
    exe, check = bindir / "rendezvous", bindir / "rendezvous_check_map"
    if not exe.exists() or not check.exists():
        print(f"object_benchmark: no {exe} / {check} (build first, or pass --bin)", file=sys.stderr)
        return 2
    experiment = Path(args.experiment) if args.experiment else root / "bringup" / "experiments" / "objects_4robots.yaml"
    modes = [m for m in args.modes.split(",") if m]
    if any(m not in ("objects", "point_clouds") for m in modes):
        print(f"object_benchmark: --modes: expected objects and/or point_clouds, got {args.modes}", file=sys.stderr)
        return 2
    ok = True
    rows = []
    comparisons = []
    for seed in [int(s) for s in args.seeds.split(",") if s]:
        reports = {}
        for mode in modes:
            out = Path(args.out) / f"seed{seed}" / mode
            exp = write_mode_experiment(experiment, mode, args.domain_base, Path(args.out))
            t0 = time.time()
            print(f"[bench] seed {seed}, exchange {mode}: rendezvous run {exp} --seed {seed} --out {out}", flush=True)
            run = subprocess.run([str(exe), "run", str(exp), "--seed", str(seed), "--out", str(out), "--quiet"],
                                 capture_output=True, text=True)
            if run.returncode != 0:
                print(f"[bench] seed {seed}, {mode}: FAILED (exit {run.returncode})\n{run.stderr[-2000:]}")
                ok = False
                continue
            reports[mode] = (json.loads((out / "report.json").read_text()), out, time.time() - t0)
        comparisons.append((seed, {m: r for m, (r, _, _) in reports.items()}))
        if "objects" not in reports:
            continue
        r, out, wall = reports["objects"]
        chk = subprocess.run([str(check), str(out)], capture_output=True, text=True)
        robots = sorted(r["ate_m"].keys())
        worst = max(r["ate_m"][k] / max(1e-9, r["ate_centralized_m"][k]) for k in robots)
        om = sum(r["memory_bytes"]["object_map"][k] for k in robots)
        pc = sum(r["memory_bytes"]["point_cloud_map"][k] for k in robots)
        so = sum(r["link_setup_bytes"]["objects"][k] for k in robots)
        sc = sum(r["link_setup_bytes"]["point_clouds_estimate"][k] for k in robots)
        rows.append((seed, r, worst, om, pc, so, sc, chk.returncode == 0, wall))
        ok = ok and worst <= 1.05 and chk.returncode == 0
        print(f"\nseed {seed}: {r['inter_robot_edges']} inter-robot constraints, "
              f"{r['objects_seen_by_several_robots']} objects mapped by several robots, map check "
              f"{'ok' if chk.returncode == 0 else 'FAILED'}")
        print(f"{'robot':8}{'ATE m':>9}{'ATE cent':>10}{'ratio':>7}{'object map B':>14}{'cloud map B':>13}"
              f"{'mem ratio':>11}{'setup obj B':>13}{'cloud est. B':>15}{'est. ratio':>13}")
        for k in robots:
            a, c = r["ate_m"][k], r["ate_centralized_m"][k]
            o, p = r["memory_bytes"]["object_map"][k], r["memory_bytes"]["point_cloud_map"][k]
            x, y = r["link_setup_bytes"]["objects"][k], r["link_setup_bytes"]["point_clouds_estimate"][k]
            print(f"{k:8}{a:9.3f}{c:10.3f}{a / max(c, 1e-9):7.3f}{o:14.0f}{p:13.0f}{p / max(o, 1):11.0f}"
                  f"{x:13.0f}{y:15.0f}{(y / x if x else float('nan')):13.0f}")
        print(f"object position RMSE {r['object_position_rmse_m']:.3f} m over {r['objects_evaluated']} objects; "
              f"wall {r['wall_time_s']:.0f} s")
        print(chk.stdout.strip())
    if rows:
        print("\nsummary (all robots of a run summed):")
        print(f"{'seed':6}{'worst ATE ratio':>17}{'objects RMSE m':>16}{'memory ratio':>14}{'setup ratio est.':>18}{'wall s':>8}")
        for seed, r, worst, om, pc, so, sc, good, wall in rows:
            print(f"{seed:<6}{worst:17.3f}{r['object_position_rmse_m']:16.3f}{pc / max(om, 1):14.0f}"
                  f"{(sc / so if so else float('nan')):18.0f}{wall:8.0f}")
        print("thesis: memory 1.2-2.1 GB vs ~1.9 MB (~1e3); link setup 14-19 MB vs 0.12-0.22 kB (~1e5)")
    for seed, by_mode in comparisons:
        print_comparison(seed, by_mode)
    return 0 if ok and (rows or comparisons) else 1


def write_mode_experiment(experiment, mode, domain_base, out_root):
    """A copy of the experiment with objects.exchange (and domain_base) set; stdlib only, so a
    line edit: the experiment files keep one `objects:` section and `domain_base:` line."""
    lines = experiment.read_text().splitlines()
    edited, in_objects = [], False
    for line in lines:
        if in_objects and line.strip().startswith("exchange:"):
            continue  # replaced below
        if domain_base is not None and line.strip().startswith("domain_base:"):
            line = line[: len(line) - len(line.lstrip())] + f"domain_base: {domain_base}"
        edited.append(line)
        in_objects = line.startswith("objects:") or (in_objects and line.startswith(" "))
        if line.startswith("objects:"):
            edited.append(f"  exchange: {mode}")
    if not any(l.startswith("objects:") for l in lines):
        edited += ["objects:", f"  exchange: {mode}"]
    out_root.mkdir(parents=True, exist_ok=True)
    path = out_root / f"{experiment.stem}_{mode}.yaml"
    path.write_text("\n".join(edited) + "\n")
    return path


def print_comparison(seed, by_mode):
    """Per robot pair: payload and wire bytes and link set-up seconds of each mode."""
    pairs = {}
    for mode, r in by_mode.items():
        for p in r.get("link_setup_pairs", []):
            pairs.setdefault((p["from"], p["to"]), {})[mode] = p
    print(f"\nseed {seed}: link set-up per robot pair, measured at the radios ({', '.join(by_mode)})")
    print(f"{'pair':8}{'obj payload B':>15}{'obj wire B':>12}{'obj s':>8}{'cloud payload B':>17}{'cloud wire B':>14}"
          f"{'cloud s':>12}{'chunks':>10}")
    def sec(v):
        return f"{v:.1f}" if isinstance(v, (int, float)) else str(v)
    for (a, b), m in sorted(pairs.items()):
        o, c = m.get("objects"), m.get("point_clouds")
        row = f"{a}->{b}".ljust(8)
        row += f"{o['payload_bytes']:15.0f}{o['wire_bytes']:12.0f}{sec(o['seconds']):>8}" if o else f"{'-':>15}{'-':>12}{'-':>8}"
        if c:
            chunks = f"{int(c['chunks_received'])}/{int(c['chunks_total'])}"
            row += f"{c['payload_bytes']:17.0f}{c['wire_bytes']:14.0f}{sec(c['seconds']):>12}{chunks:>10}"
        else:
            row += f"{'-':>17}{'-':>14}{'-':>12}{'-':>10}"
        print(row)
    for mode, r in by_mode.items():
        tot = sum(r["link_setup_bytes"][mode][k] for k in r["link_setup_bytes"][mode])
        wire = sum(r["link_setup_wire_bytes"].values())
        print(f"  {mode}: {tot:.0f} B payload crossed, {wire:.0f} B on the wire while links were up")


if __name__ == "__main__":
    sys.exit(main())

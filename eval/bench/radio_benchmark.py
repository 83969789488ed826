#!/usr/bin/env python3
"""Radio benchmark: Distributed Gauss-Seidel over DDS (`rendezvous run`) on built-in grid worlds.

Three tables, each from real multi-process runs on this host (one optimizer container and one
radio container per robot):
  1. bandwidth: a 4-robot grid world with each robot's radio limited to 1, 10, 100 kB/s; the
     rate each radio actually sent at, against the limit, and what the limit costs the team;
  2. scale: 4, 16, 49 robots without a limit; wall time, start-up, memory per process (max and
     median peak RSS of the optimizer and radio processes), the load average around each run;
     with --baseline-qos FILE the same teams again with that QoS file, side by side;
  3. bytes growth: total bytes against the number of inter-robot edges (least squares).
It reads only what the runner writes (DIR/report.json, DIR/robotK/*.log); python3 stdlib only.
Exit code: 0 every run converged and every limited robot stayed within the limit, 1 otherwise,
2 bad usage (no `rendezvous` binary).
"""

import argparse
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

GRID_SIDE = 3  # poses per robot = side^3 (27)
SEED = 1
BANDWIDTH_ROBOTS = 4
BANDWIDTH_LIMITS = [1000, 10000, 100000]  # bytes per second per robot's radio
QUICK_BANDWIDTH_LIMITS = [10000]
SCALE_ROBOTS = [4, 16, 49]
QUICK_SCALE_ROBOTS = [4]
GROWTH_ROBOTS = [4, 9, 16, 25]
QUICK_GROWTH_ROBOTS = [4, 9]
PERIOD_MS = 100  # radio.period_ms asked for (the radio may stretch it, see EffectivePeriod)
TOLERANCE = 0.05  # a limited robot may exceed its limit by at most 5 %
# Mirrors components/radio/src/radio_component.cpp (kMinBudgetBytes): the radio stretches the
# flow-controller period until one period's budget holds a 1400-byte RTPS message with headers.
RADIO_MIN_BUDGET_BYTES = 1500.0
# Domains: robot k on base + k, the team on base + 100. 30 keeps clear of the domains the
# integration tests use (test/experiments_test.sh: 0-1, 3-6, 8-23, 27-28 and their +100).
DEFAULT_DOMAIN_BASE = 30
MAX_DOMAIN_BASE = 30  # experiment.domain_base range checked by the runner

CRITERION = (
    "Within the limit: bytes <= (1 + {tol:.0%}) * limit * (T + P) + X, with T = last - first "
    "sample of the robot's links (the longest link), P = the flow-controller period the radio "
    "uses (period_ms stretched so one period holds 1500 B), X = one average message per link. "
    "Why: the radio stamps a sample when it hands it to the asynchronous writer, so the window "
    "opens with a full period's budget (limit * P) that the controller may send at once, and "
    "closes on the last round, stamped when queued but sent after the window (X). Bytes are CDR "
    "payloads; RTPS headers, which the flow controller also counts, are not, so a saturated link "
    "shows a payload rate somewhat below the limit. 'used' = bytes / (T + P + X / limit) / limit, "
    "the share of the limit the robot's radio actually kept busy.")


# ----------------------------------------------------------------------------------------------
# Finding the binaries and the processes this benchmark started.

def FindRendezvous(bin_dir):
    """The `rendezvous` CLI: --bin DIR, else next to this file (installed), else PATH, else
    ./install/bin."""
    candidates = []
    if bin_dir:
        candidates.append(Path(bin_dir) / "rendezvous")
    else:
        candidates.append(Path(__file__).resolve().parent / "rendezvous")
        on_path = shutil.which("rendezvous")
        if on_path:
            candidates.append(Path(on_path))
        candidates.append(Path("install/bin/rendezvous"))
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            container = c.resolve().parent / "rendezvous_container"
            if not container.is_file():
                raise SystemExit(f"radio_benchmark: {container} is missing (the runner starts it "
                                 f"from next to {c})")
            return c.resolve()
    where = bin_dir if bin_dir else "next to this script, on PATH or in ./install/bin"
    print(f"radio_benchmark: no rendezvous executable in {where} (use --bin DIR)", file=sys.stderr)
    sys.exit(2)


def ContainerProcesses():
    """[(pid, argv)] of every rendezvous_container on this host."""
    out = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            raw = Path(f"/proc/{entry}/cmdline").read_bytes()
        except OSError:
            continue
        argv = [a.decode(errors="replace") for a in raw.split(b"\0") if a]
        if argv and os.path.basename(argv[0]) == "rendezvous_container":
            out.append((int(entry), argv))
    return out


def ArgAfter(argv, flag):
    return argv[argv.index(flag) + 1] if flag in argv and argv.index(flag) + 1 < len(argv) else None


def OwnedBy(argv, run_dir):
    out = ArgAfter(argv, "--out")
    return out is not None and os.path.abspath(out).startswith(str(run_dir) + os.sep)


def ForeignDomains(run_root):
    """Domains used by rendezvous_container processes that this benchmark did not start."""
    domains, count = set(), 0
    for _, argv in ContainerProcesses():
        if OwnedBy(argv, run_root):
            continue
        count += 1
        d = ArgAfter(argv, "--domain")
        if d and d.isdigit():
            domains.add(int(d))
        params = ArgAfter(argv, "--params")
        try:
            for line in Path(params).read_text().splitlines():
                if line.strip().startswith("team_domain:"):
                    domains.add(int(line.split(":", 1)[1]))
        except (OSError, TypeError, ValueError):
            pass
    return domains, count


def PickDomainBase(robots, forced, run_root):
    """The domain base whose domains (base..base+N-1, base+100) overlap the fewest domains in use
    by other experiments on this host; ties go to the base closest to DEFAULT_DOMAIN_BASE."""
    if forced is not None:
        return forced, 0
    foreign, _ = ForeignDomains(run_root)
    best = None
    for base in range(0, MAX_DOMAIN_BASE + 1):
        mine = set(range(base, base + robots)) | {base + 100}
        key = (len(mine & foreign), abs(base - DEFAULT_DOMAIN_BASE))
        if best is None or key < best[0]:
            best = (key, base)
    return best[1], best[0][0]


def KillLeftovers(run_dir):
    """Kills (by pid) the containers this run started that are still alive; returns their names."""
    left = [(pid, argv) for pid, argv in ContainerProcesses() if OwnedBy(argv, run_dir)]
    for pid, _ in left:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return [f"pid {pid} ({' '.join(argv[1:9])})" for pid, argv in left]


def WaitIdle(seconds, run_root):
    """Waits up to `seconds` for other experiments' containers to finish; returns how many remain
    (they share the 2 cores and make wall times look worse)."""
    deadline = time.monotonic() + seconds
    while True:
        _, count = ForeignDomains(run_root)
        if count == 0 or time.monotonic() >= deadline:
            return count
        time.sleep(2)


# ----------------------------------------------------------------------------------------------
# One experiment.

def ExperimentYaml(name, robots, bytes_per_second, domain_base, timeout_s):
    return (f"# Generated by eval/bench/radio_benchmark.py.\n"
            f"experiment:\n  name: {name}\n  dataset: grid\n  robots: {robots}\n"
            f"  grid_side: {GRID_SIDE}\n  seed: {SEED}\n  domain_base: {domain_base}\n"
            f"  timeout_s: {timeout_s:g}\nradio:\n  bytes_per_second: {bytes_per_second:g}\n"
            f"  period_ms: {PERIOD_MS}\noptimizer:\n  method: dgs\n")


def Diagnose(run_dir, stderr_text, robots):
    """Why a run failed, from the runner's message and the robots' logs."""
    lines = []
    failed = [l for l in stderr_text.splitlines() if "failed" in l or "error" in l.lower()]
    if failed:
        lines.append("runner: " + failed[-1].strip())
    done = sum((run_dir / f"robot{k}" / "result.json").exists() for k in range(robots))
    lines.append(f"{done}/{robots} robots wrote result.json")
    last_states, errors, waits = {}, [], []
    radio_out = radio_in = radios = 0
    for log in sorted(run_dir.glob("robot*/*.log")):
        try:
            text = log.read_text(errors="replace").splitlines()
        except OSError:
            continue
        for l in text:
            low = l.lower()
            if any(w in low for w in ("error", "exception", "terminate", "abort", "fail",
                                      "cannot", "timed out", "signal")):
                errors.append(f"{log.relative_to(run_dir)}: {l.strip()}")
        if log.name == "optimizer.log" and text:
            # "[robot K] optimizer robot K: running, rotation rounds R, pose rounds P; waiting for ..."
            state, _, waiting = text[-1].split(":", 1)[-1].strip().partition("; waiting for ")
            last_states.setdefault(state, []).append(log.parent.name)
            if waiting:
                waits.append((log.parent.name, waiting))
        if log.name == "radio.log" and text:
            words = text[-1].split()  # "... radio robot K: A out, D dropped, I in, link up"
            try:
                radio_out += int(words[words.index("out,") - 1])
                radio_in += int(words[words.index("in,") - 1])
                radios += 1
            except (ValueError, IndexError):
                pass
    for state, who in sorted(last_states.items(), key=lambda kv: -len(kv[1])):
        lines.append(f"{len(who)} optimizer logs end with '{state}' ({', '.join(who[:6])}"
                     f"{', ...' if len(who) > 6 else ''})")
    # What the stuck robots wait for (DgsNode::WaitingFor), most-awaited first, and the robots
    # waiting for the fewest things (they usually miss one message that never arrives).
    awaited = {}
    for who, what in waits:
        for item in what.split(", "):
            awaited.setdefault(item, []).append(who)
    for item, who in sorted(awaited.items(), key=lambda kv: (-len(kv[1]), kv[0]))[:5]:
        lines.append(f"{len(who)} robots wait for {item}")
    for who, what in sorted(waits, key=lambda w: (w[1].count(", "), w[0]))[:4]:
        lines.append(f"{who} waits for {what[:200]}")
    if radios:
        lines.append(f"{radios} radios' last status lines: {radio_out} samples out to the team, "
                     f"{radio_in} in to their robots (the radios were still moving data)")
    lines.extend(errors[:10])
    if len(errors) > 10:
        lines.append(f"... {len(errors) - 10} more error lines in {run_dir}/robot*/*.log")
    return lines


def WaitSampling(proc, timeout, run_dir, peaks):
    """proc.wait(timeout), reading every second the peak resident memory (VmHWM in
    /proc/PID/status, what the runner's max_rss_bytes reports) of this run's containers into
    `peaks`, so that a run that times out (no report.json) still shows its memory."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            return proc.wait(timeout=1.0)
        except subprocess.TimeoutExpired:
            if time.monotonic() >= deadline:
                raise
        for pid, argv in ContainerProcesses():
            if not OwnedBy(argv, run_dir):
                continue
            try:
                status = Path(f"/proc/{pid}/status").read_text()
            except OSError:
                continue
            for line in status.splitlines():
                if line.startswith("VmHWM:"):
                    kind = "radio" if ArgAfter(argv, "--components") in ("radio", "mission_radio") else "optimizer"
                    peaks[pid] = (kind, max(peaks.get(pid, (kind, 0))[1], int(line.split()[1]) * 1024))


def SampledMemory(peaks):
    """ProcessMemory's groups from WaitSampling's peaks (sampled once a second, so a lower bound
    of max_rss_bytes)."""
    groups = {"optimizer": [], "radio": []}
    for kind, hwm in peaks.values():
        groups[kind].append(hwm)
    return {k: {"max": max(v) if v else float("nan"), "median": Median(v),
                "mean": sum(v) / len(v) if v else float("nan"), "count": len(v)}
            for k, v in groups.items()}


def RunExperiment(rendezvous, out_root, name, robots, bytes_per_second, args, qos=None):
    """One `rendezvous run`; `qos` (a QoS XML file) overrides --qos for this run."""
    qos = qos or args.qos
    run_dir = (out_root / name).resolve()
    run_dir.mkdir(parents=True, exist_ok=True)
    report_path = run_dir / "report.json"
    if report_path.exists():
        report_path.unlink()  # the runner writes none on failure: never read a stale one
    contended = WaitIdle(args.wait_idle, out_root.resolve())
    base, overlap = PickDomainBase(robots, args.domain_base, out_root.resolve())
    yaml_path = run_dir / "experiment.yaml"
    yaml_path.write_text(ExperimentYaml(name, robots, bytes_per_second, base, args.timeout))
    cmd = [str(rendezvous), "run", str(yaml_path), "--out", str(run_dir), "--quiet"]
    # The runner stops at experiment.timeout_s itself; coreutils timeout and ours are backstops.
    # They leave time for its shutdown: it stops the processes one by one, 3 s grace each.
    hard_timeout = args.timeout + 120 + 3.5 * 2 * robots
    if shutil.which("timeout"):
        cmd = ["timeout", "--kill-after=30", f"{hard_timeout:g}"] + cmd
    if not args.quiet:
        print(f"[bench] {name}: {robots} robots, limit "
              f"{'none' if bytes_per_second == 0 else f'{bytes_per_second:g} B/s'}, domains "
              f"{base}..{base + robots - 1} + {base + 100}"
              + (f" ({overlap} shared with other experiments!)" if overlap else "")
              + (f", {contended} foreign containers running" if contended else ""),
              file=sys.stderr, flush=True)
    load_before = os.getloadavg()
    t0 = time.monotonic()
    with open(run_dir / "stdout.txt", "w") as so, open(run_dir / "stderr.txt", "w") as se:
        env = dict(os.environ)
        if qos:
            env["RENDEZVOUS_QOS_FILE"] = str(Path(qos).resolve())
        proc = subprocess.Popen(cmd, stdout=so, stderr=se, start_new_session=True, env=env)
        peaks = {}  # pid -> (kind, VmHWM bytes): memory of runs that write no report.json
        try:
            rc = WaitSampling(proc, hard_timeout + 60, run_dir, peaks)
        except (subprocess.TimeoutExpired, KeyboardInterrupt) as e:
            os.killpg(proc.pid, signal.SIGTERM)  # the runner stops its children in order
            try:
                proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
            KillLeftovers(run_dir)
            if isinstance(e, KeyboardInterrupt):
                raise
            rc = -1
    total_s = time.monotonic() - t0
    load_after = os.getloadavg()
    leftovers = KillLeftovers(run_dir)
    # The machine's load (1-minute average, as `uptime` prints it) when the run started and
    # ended: wall times on 2 shared cores mean little without it.
    result = {"name": name, "robots": robots, "bytes_per_second": bytes_per_second,
              "domain_base": base, "domain_overlap": overlap, "foreign_containers": contended,
              "exit_code": rc, "total_s": total_s, "dir": str(run_dir), "failure": None,
              "qos_file": str(Path(qos).resolve()) if qos else None,
              "load_before": load_before[0], "load_after": load_after[0],
              "sampled_memory_bytes": SampledMemory(peaks)}
    stderr_text = (run_dir / "stderr.txt").read_text(errors="replace")
    if rc == 0 and report_path.exists():
        result["report"] = json.loads(report_path.read_text())
        if result["report"].get("converged") is not True:
            result["failure"] = "report.json says converged = false"
    else:
        why = "timed out (benchmark backstop)" if rc in (-1, 124, 137) else f"exit code {rc}"
        result["failure"] = why
        result["diagnosis"] = Diagnose(run_dir, stderr_text, robots)
    if leftovers:
        result["failure"] = (result["failure"] or "") + f"; {len(leftovers)} processes left behind"
        result["leftovers"] = leftovers
    if not args.quiet:
        status = "ok" if not result["failure"] else "FAILED: " + result["failure"]
        print(f"[bench] {name}: {status} in {total_s:.1f} s (load {load_before[0]:.1f} -> "
              f"{load_after[0]:.1f})", file=sys.stderr, flush=True)
        for l in result.get("diagnosis", []):
            print(f"[bench]   {l}", file=sys.stderr)
    return result


class Runs:
    """Runs each distinct experiment once (the scale and growth tables share runs)."""

    def __init__(self, rendezvous, out_root, args):
        self.rendezvous, self.out_root, self.args = rendezvous, out_root, args
        self.cache = {}

    def Get(self, robots, bytes_per_second=0, baseline=False):
        """baseline: with --baseline-qos instead of --qos (runs named *_baseline)."""
        key = (robots, bytes_per_second, baseline)
        if key not in self.cache:
            name = (f"grid{robots}_side{GRID_SIDE}" + (f"_{bytes_per_second:g}Bps" if bytes_per_second else "")
                    + ("_baseline" if baseline else ""))
            qos = self.args.baseline_qos if baseline else None
            self.cache[key] = RunExperiment(self.rendezvous, self.out_root, name, robots,
                                            bytes_per_second, self.args, qos)
        return self.cache[key]

    def All(self):
        return list(self.cache.values())


# ----------------------------------------------------------------------------------------------
# Metrics and tables.

def EffectivePeriod(bytes_per_second):
    """(period_s, budget_bytes) of the radio's flow controller for this limit."""
    period_ms = max(PERIOD_MS, math.ceil(1000.0 * RADIO_MIN_BUDGET_BYTES / bytes_per_second))
    return period_ms / 1000.0, bytes_per_second * period_ms / 1000.0


def RobotLinkRates(report, limit):
    """Per robot: its links' bytes over the longest link's window, against the limit."""
    period_s, budget = EffectivePeriod(limit)
    per_robot = {}
    for link in report.get("links", []):
        per_robot.setdefault(int(link["from"]), []).append(link)
    rows = []
    for robot, links in sorted(per_robot.items()):
        sent = [l for l in links if l["messages"] > 0]
        total = sum(l["bytes"] for l in links)
        window = max((l["seconds"] for l in links), default=0.0)
        last_round = sum(l["bytes"] / l["messages"] for l in sent)
        allowed = (1 + TOLERANCE) * limit * (window + period_s) + last_round
        raw = total / window if window > 0 else float("nan")
        used = total / (window + period_s + last_round / limit) / limit
        rows.append({"robot": robot, "links": len(links), "bytes": total,
                     "messages": sum(l["messages"] for l in links),
                     "dropped": sum(l["dropped"] for l in links), "window_s": window,
                     "rate_bytes_per_s": raw, "ratio": raw / limit if window > 0 else float("nan"),
                     "used": used, "allowed_bytes": allowed, "within": total <= allowed})
    return rows, period_s, budget


def Median(v):
    if not v:
        return float("nan")
    v = sorted(v)
    return v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])


def ProcessMemory(report):
    """max / median / mean max_rss_bytes of the optimizer containers (robotK) and radios
    (radioK)."""
    groups = {"optimizer": [], "radio": []}
    for p in report.get("processes", []):
        kind = "radio" if p["name"].startswith("radio") else "optimizer"
        groups[kind].append(p["max_rss_bytes"])
    return {k: {"max": max(v) if v else float("nan"), "median": Median(v),
                "mean": sum(v) / len(v) if v else float("nan"), "count": len(v)}
            for k, v in groups.items()}


def LeastSquares(xs, ys):
    n = len(xs)
    if n < 2:
        return float("nan"), float("nan"), float("nan")
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    if sxx == 0:
        return float("nan"), float("nan"), float("nan")
    slope = sxy / sxx
    intercept = my - slope * mx
    ss_res = sum((y - (intercept + slope * x)) ** 2 for x, y in zip(xs, ys))
    ss_tot = sum((y - my) ** 2 for y in ys)
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0
    return slope, intercept, r2


def NoNaN(v):
    """JSON has no NaN: null instead."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: NoNaN(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [NoNaN(x) for x in v]
    return v


def Fmt(v, spec):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "NO"
    return format(v, spec)


def PrintTable(title, headers, rows):
    """Right-aligned columns; rows are lists of already formatted strings."""
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(headers)]
    print(title)
    print("  " + "  ".join(h.rjust(w) for h, w in zip(headers, widths)))
    for r in rows:
        print("  " + "  ".join(c.rjust(w) for c, w in zip(r, widths)))
    print()


def Converged(run):
    return run["failure"] is None


def BandwidthSection(runs, limits, failures):
    summary, detail, records = [], [], []
    all_within = True
    for limit in limits:
        run = runs.Get(BANDWIDTH_ROBOTS, limit)
        rec = {"limit_bytes_per_s": limit, "run": run["name"], "converged": Converged(run),
               "exit_code": run["exit_code"], "total_s": run["total_s"]}
        if "report" not in run:
            failures.append(f"bandwidth {limit:g} B/s: {run['failure']}")
            summary.append([f"{limit:g}", "-", "-", "NO", "-"] + ["-"] * 9)
            records.append(rec)
            continue
        r = run["report"]
        rows, period_s, budget = RobotLinkRates(r, limit)
        within = all(x["within"] for x in rows) and bool(rows)
        all_within &= within
        if not within:
            bad = [x["robot"] for x in rows if not x["within"]]
            failures.append(f"bandwidth {limit:g} B/s: robots {bad} exceed the limit by more than "
                            f"{TOLERANCE:.0%}" if rows else f"bandwidth {limit:g} B/s: no links")
        if not Converged(run):
            failures.append(f"bandwidth {limit:g} B/s: {run['failure']}")
        busiest = max(rows, key=lambda x: x["used"]) if rows else None
        dds_bytes = r["bytes_sent"]["total"]
        rec.update({"period_s": period_s, "budget_bytes": budget, "robots": rows,
                    "all_within": within, "wall_time_s": r["wall_time_s"],
                    "cost_relative_difference": r["cost_relative_difference"],
                    "bytes_sent_total": dds_bytes, "payload_min_bytes": r["payload_min_bytes"],
                    "bytes_over_payload_min": dds_bytes / r["payload_min_bytes"] if r["payload_min_bytes"] else None,
                    "radio_bytes_total": sum(x["bytes"] for x in rows),
                    "max_ratio": max((x["ratio"] for x in rows if not math.isnan(x["ratio"])), default=float("nan")),
                    "busiest_used": busiest["used"] if busiest else float("nan"),
                    "window_s": max((x["window_s"] for x in rows), default=float("nan")),
                    "iterations": r["iterations"]})
        records.append(rec)
        summary.append([f"{limit:g}", f"{period_s * 1000:.0f}", f"{budget:.0f}", Fmt(Converged(run), ""),
                        Fmt(r["wall_time_s"], ".2f"), Fmt(rec["window_s"], ".2f"),
                        Fmt(r["cost_relative_difference"], ".1e"),
                        f"{r['iterations']['rotation']}+{r['iterations']['pose']}",
                        f"{dds_bytes:.0f}", f"{r['payload_min_bytes']:.0f}",
                        Fmt(rec["bytes_over_payload_min"], ".2f"), Fmt(rec["max_ratio"], ".2f"),
                        Fmt(rec["busiest_used"], ".2f"), Fmt(within, "")])
        for x in rows:
            detail.append([f"{limit:g}", str(x["robot"]), str(x["links"]), str(x["messages"]),
                           str(x["bytes"]), Fmt(x["window_s"], ".2f"),
                           Fmt(x["rate_bytes_per_s"], ".0f"), Fmt(x["ratio"], ".2f"),
                           Fmt(x["used"], ".2f"), f"{x['allowed_bytes']:.0f}", Fmt(x["within"], "")])
    PrintTable(f"1. Bandwidth: {BANDWIDTH_ROBOTS}-robot grid world (side {GRID_SIDE}, seed {SEED}), "
               f"each robot's radio limited",
               ["limit B/s", "period ms", "budget B", "converged", "wall s", "window s", "cost rel diff",
                "rounds", "DDS bytes", "payload min", "DDS/min", "max raw ratio", "busiest used",
                "within +5%"], summary)
    PrintTable("   per robot radio (all links of a robot share its budget)",
               ["limit B/s", "robot", "links", "msgs", "bytes", "window s", "B/s", "ratio",
                "used", "allowed B", "within"], detail)
    print("   ratio = bytes / window / limit (window = first to last sample of the robot's links); on a")
    print("   window of a few controller periods it says little (one period may carry a whole budget).")
    print("   wall s - window s = time before the radios forwarded anything (discovery, and a first")
    print("   round lost before the robot's writer and its radio matched, resent after the runner's")
    print("   resend period: max(0.2 s, 20 kB / limit)).")
    print(textwrap.fill(CRITERION.format(tol=TOLERANCE), width=98, initial_indent="   ",
                        subsequent_indent="   "))
    print()
    return {"criterion": CRITERION.format(tol=TOLERANCE), "runs": records, "all_within": all_within}


def ScaleSection(runs, counts, failures, baseline_qos=None):
    rows, records = [], []
    mb = 1024.0 * 1024.0
    variants = [("current", False)] + ([("baseline", True)] if baseline_qos else [])
    for n in counts:
        for label, baseline in variants:
            run = runs.Get(n, baseline=baseline)
            rec = {"robots": n, "qos": label, "run": run["name"], "converged": Converged(run),
                   "exit_code": run["exit_code"], "total_s": run["total_s"],
                   "load_before": run["load_before"], "load_after": run["load_after"],
                   "qos_file": run["qos_file"], "diagnosis": run.get("diagnosis")}
            if not Converged(run) and not baseline:
                failures.append(f"scale {n} robots: {run['failure']}")
            load = f"{run['load_before']:.0f}-{run['load_after']:.0f}"
            if "report" not in run:
                # No report.json: the memory sampled from /proc while it ran (marked ~).
                mem = run["sampled_memory_bytes"]
                rec["sampled_memory_bytes"] = mem
                rows.append([str(n), label, str(mem["optimizer"]["count"] + mem["radio"]["count"]),
                             "NO", "-", Fmt(run["total_s"], ".1f"), load, "-"]
                            + ["~" + Fmt(mem[k][s] / mb, ".1f") for k in ("optimizer", "radio")
                               for s in ("max", "median")] + ["-", "-"])
                records.append(rec)
                continue
            r = run["report"]
            mem = ProcessMemory(r)
            rec.update({"processes": len(r["processes"]), "wall_time_s": r["wall_time_s"],
                        "startup_time_s": r["startup_time_s"], "memory_bytes": mem,
                        "cost_relative_difference": r["cost_relative_difference"],
                        "iterations": r["iterations"], "inter_robot_edges": r["inter_robot_edges"]})
            records.append(rec)
            rows.append([str(n), label, str(len(r["processes"])), Fmt(Converged(run), ""),
                         Fmt(r["wall_time_s"], ".2f"), Fmt(run["total_s"], ".1f"), load,
                         Fmt(r["startup_time_s"], ".3f"),
                         Fmt(mem["optimizer"]["max"] / mb, ".1f"),
                         Fmt(mem["optimizer"]["median"] / mb, ".1f"),
                         Fmt(mem["radio"]["max"] / mb, ".1f"), Fmt(mem["radio"]["median"] / mb, ".1f"),
                         f"{r['iterations']['rotation']}+{r['iterations']['pose']}",
                         Fmt(r["cost_relative_difference"], ".1e")])
    PrintTable(f"2. Scale: grid worlds (side {GRID_SIDE}, seed {SEED}), no bandwidth limit",
               ["robots", "qos", "procs", "converged", "wall s", "total s", "load", "startup s",
                "opt RSS max MB", "opt RSS median MB", "radio RSS max MB", "radio RSS median MB",
                "rounds", "cost rel diff"], rows)
    print("   wall s = the runner's spawn to last result.json; total s = the whole `rendezvous run`")
    print("   (plus the in-process reference and shutdown); startup s = time to spawn every process")
    print("   (DDS discovery is inside wall s); RSS = max_rss_bytes (peak resident memory, shared")
    print("   library pages included) of each process; load = 1-minute load average at the start and")
    print("   the end of the run (2 cores; other jobs on the machine count); ~ = a run without")
    print("   report.json (timed out): VmHWM of its processes read from /proc once a second.")
    if baseline_qos:
        print(f"   qos: current = {runs.args.qos or 'the containers own lookup'}, "
              f"baseline = {baseline_qos} (its failures do not fail the benchmark)")
    print()
    return {"runs": records}


def GrowthSection(runs, counts, failures):
    rows, xs, ys, yr, records = [], [], [], [], []
    for n in counts:
        run = runs.Get(n)
        rec = {"robots": n, "run": run["name"], "converged": Converged(run)}
        if "report" not in run:
            failures.append(f"growth {n} robots: {run['failure']}")
            rows.append([str(n)] + ["-"] * 6)
            records.append(rec)
            continue
        if not Converged(run):
            failures.append(f"growth {n} robots: {run['failure']}")
        r = run["report"]
        edges = r["inter_robot_edges"]
        dds = r["bytes_sent"]["total"]
        rounds = r["iterations"]["rotation"] + r["iterations"]["pose"]
        radio = sum(l["bytes"] for l in r.get("links", []))
        xs.append(edges)
        ys.append(dds)
        yr.append(dds / rounds if rounds else float("nan"))
        rec.update({"inter_robot_edges": edges, "bytes_sent_total": dds, "radio_bytes": radio,
                    "payload_min_bytes": r["payload_min_bytes"], "rounds": rounds})
        records.append(rec)
        rows.append([str(n), str(edges), f"{dds:.0f}", f"{radio:.0f}", f"{r['payload_min_bytes']:.0f}",
                     str(rounds), Fmt(dds / edges if edges else None, ".1f")])
    slope, intercept, r2 = LeastSquares(xs, ys)
    slope_r, intercept_r, r2_r = LeastSquares(xs, yr)
    PrintTable(f"3. Bytes growth: grid worlds (side {GRID_SIDE}, seed {SEED}), no bandwidth limit",
               ["robots", "inter-robot edges", "DDS bytes", "radio bytes", "payload min", "rounds",
                "DDS bytes/edge"], rows)
    print(f"   least squares, DDS bytes = {Fmt(intercept, '.1f')} + {Fmt(slope, '.2f')} * edges, "
          f"R^2 = {Fmt(r2, '.4f')}  (n = {len(xs)})")
    print(f"   per round,     DDS bytes/round = {Fmt(intercept_r, '.1f')} + {Fmt(slope_r, '.2f')} * "
          f"edges, R^2 = {Fmt(r2_r, '.4f')}")
    print("   DDS bytes = the optimizers' serialized samples (bytes_sent.total); radio bytes = what")
    print("   the radios forwarded to the team domain (links).")
    print()
    return {"runs": records, "fit": {"slope_bytes_per_edge": slope, "intercept_bytes": intercept,
                                     "r2": r2},
            "fit_per_round": {"slope_bytes_per_edge": slope_r, "intercept_bytes": intercept_r,
                              "r2": r2_r}}


# ----------------------------------------------------------------------------------------------

def Main():
    ap = argparse.ArgumentParser(
        description="Distributed Gauss-Seidel over DDS with the radio between robots: bandwidth "
                    "limits, scale and bytes growth on built-in grid worlds (rendezvous run).",
        epilog="Exit code 0: every run converged and every limited robot stayed within "
               f"+{TOLERANCE:.0%} of its limit; 1 otherwise; 2 no rendezvous binary.")
    ap.add_argument("--bin", help="directory with rendezvous and rendezvous_container (default: "
                                  "next to this script when installed, else rendezvous on PATH, "
                                  "else ./install/bin)")
    ap.add_argument("--out", default="out/bench_radio", help="output folder (default %(default)s)")
    ap.add_argument("--quick", action="store_true",
                    help="smoke subset: 10 kB/s only, 4 robots, growth on 4 and 9 robots")
    ap.add_argument("--json", help="also write every number to this JSON file")
    ap.add_argument("--sections", default="bandwidth,scale,growth",
                    help="comma-separated subset of bandwidth,scale,growth (default: all)")
    ap.add_argument("--timeout", type=float, default=600.0,
                    help="experiment.timeout_s of each run, seconds (default %(default)g)")
    ap.add_argument("--domain-base", type=int, default=None,
                    help="force experiment.domain_base (default: the base in [0, 30] whose domains "
                         f"overlap least with other running experiments, preferring {DEFAULT_DOMAIN_BASE})")
    ap.add_argument("--wait-idle", type=float, default=0.0,
                    help="seconds to wait for other experiments' containers to finish before each "
                         "run (default %(default)g)")
    ap.add_argument("--qos", help="Fast DDS QoS XML for every process (sets RENDEZVOUS_QOS_FILE; "
                                  "default: the containers' own lookup)")
    ap.add_argument("--baseline-qos",
                    help="also run the scale section's teams with this QoS XML (e.g. an older "
                         "bringup/qos/rendezvous_qos.xml) and print them side by side")
    ap.add_argument("--scale-robots",
                    help="comma-separated team sizes of the scale section (default "
                         f"{','.join(map(str, SCALE_ROBOTS))}; --quick: "
                         f"{','.join(map(str, QUICK_SCALE_ROBOTS))})")
    ap.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    args = ap.parse_args()
    sections = [s.strip() for s in args.sections.split(",") if s.strip()]
    unknown = set(sections) - {"bandwidth", "scale", "growth"}
    if unknown:
        ap.error(f"--sections: unknown {sorted(unknown)}")
    if args.qos and not Path(args.qos).is_file():
        ap.error(f"--qos: no file {args.qos}")
    if args.baseline_qos and not Path(args.baseline_qos).is_file():
        ap.error(f"--baseline-qos: no file {args.baseline_qos}")
    if args.scale_robots is not None:
        try:
            args.scale_robots = [int(x) for x in args.scale_robots.split(",") if x.strip()]
        except ValueError:
            ap.error(f"--scale-robots: not a comma-separated list of integers: {args.scale_robots}")
        if not args.scale_robots or any(n < 2 or n > 100 for n in args.scale_robots):
            ap.error("--scale-robots: team sizes must be in [2, 100]")
    if args.domain_base is not None and not 0 <= args.domain_base <= MAX_DOMAIN_BASE:
        ap.error(f"--domain-base must be in [0, {MAX_DOMAIN_BASE}]")

    rendezvous = FindRendezvous(args.bin)
    out_root = Path(args.out)
    out_root.mkdir(parents=True, exist_ok=True)
    runs = Runs(rendezvous, out_root, args)
    failures = []
    results = {"binary": str(rendezvous), "quick": args.quick, "grid_side": GRID_SIDE, "seed": SEED,
               "qos_file": args.qos, "baseline_qos_file": args.baseline_qos}
    t0 = time.monotonic()
    print(f"radio benchmark ({'quick' if args.quick else 'full'}), {rendezvous}, outputs in {out_root}/"
          + (f", QoS {args.qos}" if args.qos else "") + "\n")
    if "bandwidth" in sections:
        results["bandwidth"] = BandwidthSection(
            runs, QUICK_BANDWIDTH_LIMITS if args.quick else BANDWIDTH_LIMITS, failures)
    if "scale" in sections:
        counts = args.scale_robots or (QUICK_SCALE_ROBOTS if args.quick else SCALE_ROBOTS)
        results["scale"] = ScaleSection(runs, counts, failures, args.baseline_qos)
    if "growth" in sections:
        results["growth"] = GrowthSection(
            runs, QUICK_GROWTH_ROBOTS if args.quick else GROWTH_ROBOTS, failures)

    contended = [r["name"] for r in runs.All() if r["foreign_containers"] or r["domain_overlap"]]
    if contended:
        print(f"note: other experiments were running during {', '.join(contended)} (times are "
              f"pessimistic; see foreign_containers/domain_overlap in the JSON)")
    print("runs: " + ", ".join(f"{r['name']} {r['total_s']:.1f} s" for r in runs.All()))
    print(f"benchmark time {time.monotonic() - t0:.1f} s")
    for r in runs.All():
        if r["failure"]:
            print(f"FAILED {r['name']}: {r['failure']} (see {r['dir']})")
            for l in r.get("diagnosis", []):
                print(f"  {l}")
    for f in dict.fromkeys(failures):
        if "exceed" in f:
            print(f"FAILED {f}")
    results["runs"] = [{k: v for k, v in r.items() if k != "report"} for r in runs.All()]
    results["failures"] = list(dict.fromkeys(failures))
    results["ok"] = not failures
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        with open(args.json, "w") as f:
            json.dump(NoNaN(results), f, indent=2, default=str)
    print("ok" if not failures else f"{len(results['failures'])} failure(s)")
    return 0 if not failures else 1


if __name__ == "__main__":
    try:
        sys.exit(Main())
    except KeyboardInterrupt:
        print("radio_benchmark: interrupted (the current run's processes were stopped)", file=sys.stderr)
        sys.exit(130)

"""scripts/soak: the real-time sim loop under the supervisor with seeded
random faults (the faults and the checks: scripts/soak; figures: soak_eval.py)."""
import argparse
import csv
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time

from . import frames as fr
from . import cli, instance, lcmlog, procs, soak_eval

FIRST_S = 5.0          # past the start-up init and every service's startup grace (3 s)
HOLD_S = 0.5           # rig.hold_s: the trajectory's t=0 is this long after the rig starts
DEFAULT_INSTANCE = 167  # ports 8001, 8002


def log(msg):
    print(f"soak: {msg}", file=sys.stderr, flush=True)


def pid_of(sup, service):
    for p in procs.children(sup.pid):
        av = procs.argv(p)
        if procs.service_name(av) == service and not procs.waiting_spare(p, av):
            return p
    return None


def sampler(sup, samples, stop):
    """(wall, pid, service, rss_kb, fds) of the supervisor and its children, every 1 s."""
    while not stop.is_set():
        now = time.time()
        for p in [sup.pid] + procs.children(sup.pid):
            av = procs.argv(p)
            if p != sup.pid and procs.waiting_spare(p, av):
                continue  # a spare's samples start at its promotion: it opens its sockets then
            s = procs.rss_fds(p)
            name = "supervisor" if p == sup.pid else procs.service_name(av)
            if s and name and name != "stickies-analyze":  # the analysis after the run is no service
                samples.append((now, p, name, s[0], s[1]))
        stop.wait(1.0)


def inject(ev, sup):
    """Injects one scheduled fault; its record (wall time, note)."""
    rt = signal.SIGRTMIN
    kind, svc = ev["kind"], ev["service"]
    rec = dict(ev, wall=time.time(), note="")
    if kind == "leave":
        log(f"{ev['at_s']:7.2f} s leave (in the trajectory)")
        return rec  # in the trajectory; rec["wall"] is refined from the frames
    pid = pid_of(sup, svc)
    if pid is None:
        rec["note"] = f"no pid for {svc}"
        return rec
    rec["wall"] = time.time()
    try:
        if kind == "kill9":
            os.kill(pid, signal.SIGKILL)
        elif kind == "stop":
            os.kill(pid, signal.SIGSTOP)
            t_end = time.time() + 5.0
            while time.time() < t_end and pid_of(sup, svc) in (pid, None) and sup.poll() is None:
                time.sleep(0.01)
            try:
                os.kill(pid, signal.SIGCONT)  # not restarted within 5 s: let it go
            except ProcessLookupError:
                pass
        elif kind == "ring_full":
            os.kill(pid, signal.SIGSTOP)
            time.sleep(ev["dur_s"])
            os.kill(pid, signal.SIGCONT)
        else:
            os.kill(pid, {"drop": rt + 1, "delay": rt + 2, "camera_gone": rt + 3}[kind])
            time.sleep(ev["dur_s"])
            try:
                os.kill(pid, rt + 4)
            except ProcessLookupError:
                rec["note"] = "exited during the fault"
    except ProcessLookupError:
        rec["note"] = "gone before the fault"
    log(f"{ev['at_s']:7.2f} s {kind} {svc or ''} {rec['note']}")
    return rec


def fmt(v, nd=0):
    if v is None:
        return "-"
    return f"{v:.{nd}f}" if isinstance(v, float) else str(v)


def table(summary, results, run_s, seed, fps, nframes, rc, load0, load1):
    kinds = {}
    for r in results:
        d = kinds.setdefault(r["kind"], {"n": 0, "ok": 0, "rec": [], "mis": 0})
        d["n"] += 1
        d["ok"] += r["survived"]
        d["mis"] += r["misaligned"]
        if r["recovered_ms"] is not None:
            d["rec"].append(r["recovered_ms"])
    comp = summary["completeness"]
    lines = [f"soak: {run_s:g} s real time, seed {seed}, {nframes} frames ({fmt(fps, 1)} fps), supervisor exit {rc}, "
             f"load {load0:.1f} -> {load1:.1f} on {os.cpu_count()} CPUs", "",
             "| fault | injected | survived | recovered p50 / max ms | misaligned |", "|---|---|---|---|---|"]
    for k, d in sorted(kinds.items()):
        rec = sorted(d["rec"])
        p50 = rec[len(rec) // 2] if rec else None
        lines.append(f"| {k} | {d['n']} | {d['ok']} | {fmt(p50)} / {fmt(max(rec) if rec else None)} | {d['mis']} |")
    lines.append(f"| **all** | {len(results)} | {summary['faults_survived']} | | {summary['misaligned_frames']} |")
    lines += ["", f"time not tracking: {fmt(summary['time_not_tracking_s'], 2)} s ({summary['not_tracking_frames']} "
              f"frames); misaligned frames shown: {summary['misaligned_frames']} ({summary['misaligned_leave_vanish']} "
              "of them the frame in which the sheet vanishes)",
              f"log completeness: control {comp['control']['logged']} / {comp['control']['published']} "
              f"logged, bulk {comp['bulk']['logged']} / {comp['bulk']['published']}; records lost "
              f"{summary['records_lost']}", "", "| process | life s | RSS start / end kB | RSS growth kB | fds start / end |",
              "|---|---|---|---|---|"]
    for n, g in sorted(summary["growth"].items()):
        lines.append(f"| {n} | {g['life_s']} | {g['rss_start_kb']} / {g['rss_end_kb']} | {g['rss_growth_kb']} | "
                     f"{g['fds_start']} / {g['fds_end']} |")
    return "\n".join(lines)


def timeline(path, rows, injected, results, samples, summary, seed, t_ref):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("matplotlib missing: no timeline.png")
        return
    fig, ax = plt.subplots(3, 1, figsize=(14, 8), sharex=True, gridspec_kw={"height_ratios": [3, 1, 2]})
    xs = [r["wall"] - t_ref for r in rows]
    al = [r["align"] if r["track"] and math.isfinite(r["align"]) else math.nan for r in rows]
    ax[0].plot(xs, al, ",", color="tab:blue")
    ax[0].axhline(fr.ALIGNED_PX, color="tab:red", lw=0.8, ls="--")
    ax[0].set_yscale("log")
    ax[0].set_ylabel("alignment px\n(TRACK frames)")
    colors = {"kill9": "tab:red", "stop": "tab:orange", "ring_full": "tab:brown", "drop": "tab:purple",
              "delay": "tab:pink", "camera_gone": "tab:gray", "leave": "tab:green"}
    for rec, r in zip(injected, results):
        x0 = rec["wall"] - t_ref
        for axi in ax[:2]:
            axi.axvspan(x0, x0 + max(rec["dur_s"], 0.05), color=colors.get(rec["kind"], "k"), alpha=0.3)
        ax[0].annotate(rec["kind"] + ("" if not rec["service"] else "\n" + rec["service"].split("_")[0]),
                       (x0, 1.0), xycoords=("data", "axes fraction"), fontsize=6, va="top",
                       color="k" if r["survived"] else "red")
    ax[1].step(xs, [1 if fr.good(r) else 0 for r in rows], where="post", lw=0.6)
    ax[1].set_ylabel("tracking\n(aligned)")
    ax[1].set_yticks([0, 1])
    by_name = {}
    for w, p, n, rss, fds in samples:
        by_name.setdefault(n, []).append((w - t_ref, rss / 1024.0))
    for n, ss in sorted(by_name.items()):
        ax[2].plot([s[0] for s in ss], [s[1] for s in ss], ".", ms=2, label=n)
    ax[2].set_ylabel("RSS MB")
    ax[2].set_xlabel("s since the first frame")
    ax[2].legend(fontsize=6, ncol=4)
    fig.suptitle(f"soak: {len(results)} faults, {summary['faults_survived']} survived, seed {seed}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def check(rc, results, summary, max_lost_fraction):
    """The --check problems ([] = passed)."""
    problems = []
    if rc != 0:
        problems.append(f"supervisor exit {rc}")
    if not results:
        problems.append("no fault injected")
    if summary["faults_survived"] != len(results):
        problems.append(f"{len(results) - summary['faults_survived']} faults not survived")
    if summary["max_fd_growth"] is None or summary["max_fd_growth"] != 0:
        problems.append(f"fd growth {summary['max_fd_growth']}")
    comp = summary["completeness"]
    published_total = sum(c["published"] for c in comp.values())
    if summary["records_lost"] > max_lost_fraction * published_total:
        problems.append(f"{summary['records_lost']} of {published_total} records lost (allowed: {max_lost_fraction:g})")
    if comp["control"]["counter_files"] == 0:
        problems.append("no publish counters")
    return problems


def main(args=None):
    ap = argparse.ArgumentParser(prog="scripts/soak")
    cli.add_version(ap)
    cli.add_duration_s(ap, 600.0, "the soak's length", old=[("--minutes", 60.0)])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="out/soak")
    ap.add_argument("--instance", type=int, default=None, help=f"run.instance (default {DEFAULT_INSTANCE})")
    ap.add_argument("--port", type=int, default=None, help="the control port (instead of --instance)")
    cli.add_bin_dir(ap)
    ap.add_argument("--config", default="configs/sim.yaml")
    ap.add_argument("--gap", default="4,8", help="seconds between faults: uniform in [a, b]")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--max-lost-fraction", type=float, default=0.0,
                    help="--check: records lost / published allowed (default 0)")
    ap.add_argument("--set", action="append", default=[], dest="sets")
    a = ap.parse_args(args)
    if a.instance is None:
        a.instance = instance.from_port(a.port) if a.port is not None else DEFAULT_INSTANCE
    gap_lo, gap_hi = (float(x) for x in a.gap.split(","))
    out = os.path.abspath(a.out)
    subprocess.run(["rm", "-rf", out], check=True)
    os.makedirs(os.path.join(out, "counts"))

    run_s = max(FIRST_S + 4.0, a.duration_s)
    schedule = soak_eval.schedule(a.seed, FIRST_S, run_s, gap_lo, gap_hi)
    log(f"{len(schedule)} faults in {run_s:g} s of loop time (seed {a.seed})")
    traj = os.path.join(out, "trajectory.csv")
    with open(traj, "w") as f:
        f.write(soak_eval.trajectory_csv(schedule, HOLD_S, run_s))

    inst = instance.resolve(a.bin, a.config, a.instance, a.sets)
    sets = [inst.set, "rig.clock=realtime", f"run.duration_s={run_s + 1.0:g}", f"run.out={out}", "rig.motion=static",
            f"rig.trajectory={traj}", f"rig.hold_s={HOLD_S}", f"run.seed={a.seed}",
            f"lcm.publish_counts_dir={os.path.join(out, 'counts')}",
            "faults.enabled=true", "faults.drop_fraction=0.2", "faults.delay_fraction=0.05", "faults.delay_ms=10",
            f"faults.seed={a.seed}"] + a.sets
    argv = [os.path.join(a.bin, "stickies-supervisor"), "--config", a.config, "--log-level", "info"]
    for s in sets:
        argv += ["--set", s]

    samples, injected = [], []
    suplog = os.path.join(out, "supervisor.log")
    log(f"running {run_s:g} s real time, ports {inst.port}/{inst.bulk_port}, load {os.getloadavg()[0]:.2f}; "
        f"supervisor output: {suplog}")
    load0 = os.getloadavg()[0]
    with open(suplog, "w") as lf:
        sup = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=lf, stderr=subprocess.STDOUT)
    stop = threading.Event()
    th = threading.Thread(target=sampler, args=(sup, samples, stop), daemon=True)
    th.start()
    camera_ring = inst.shm_paths()[1]
    t_wait = time.time()
    while not os.path.exists(camera_ring) and time.time() - t_wait < 60 and sup.poll() is None:
        time.sleep(0.01)
    rig_t0 = time.time()  # rig time 0 ~ its camera ring appearing (refined from frames.csv afterwards)
    try:
        for ev in schedule:
            while sup.poll() is None and time.time() - rig_t0 < ev["at_s"]:
                time.sleep(0.005)
            if sup.poll() is not None:
                break
            injected.append(inject(ev, sup))
        sup.wait(timeout=run_s + 120)
    except subprocess.TimeoutExpired:
        sup.kill()
        sup.wait()
    except KeyboardInterrupt:
        sup.send_signal(signal.SIGINT)
        sup.wait()
        raise
    finally:
        stop.set()
        th.join()
        for shm in inst.shm_paths():
            try:
                os.unlink(shm)
            except OSError:
                pass
    rc = sup.returncode
    load1 = os.getloadavg()[0]

    fp = os.path.join(out, "frames.csv")
    rows = fr.read(fp, with_wall_only=True) if os.path.exists(fp) else []
    for rec in injected:  # leave faults: their wall time from the frames' rig time
        if rec["kind"] == "leave" and rows:
            w = fr.first_at(rows, rec["at_s"])
            if w is not None:
                rec["wall"] = w
    # The rig's clock lags the wall clock when it renders fewer than camera_fps
    # frames a second, so a leave happens later than scheduled: the faults are
    # evaluated in the order they really happened.
    injected.sort(key=lambda rec: rec["wall"])
    with open(os.path.join(out, "injected.json"), "w") as f:
        json.dump({"rig_t0": rig_t0, "faults": injected}, f, indent=1)
    first_good = next((r["wall"] for r in rows if fr.good(r)), None)
    results = soak_eval.survival(injected, rows)

    fps = (len(rows) - 1) / (rows[-1]["wall"] - rows[0]["wall"]) if len(rows) > 1 else None
    after = [r for r in rows if first_good is not None and r["wall"] >= first_good]
    not_tracking_frames = sum(1 for r in after if not fr.good(r))
    growth = soak_eval.growth(samples, first_good)
    comp = {}
    for which, path, port in (("control", "loop.lcmlog", inst.port), ("bulk", "frames.lcmlog", inst.bulk_port)):
        pub, files = soak_eval.published(os.path.join(out, "counts"), port)
        comp[which] = soak_eval.completeness(lcmlog.channel_counts(os.path.join(out, path)) or {}, pub, files)
    summary = {
        "minutes": a.duration_s / 60.0, "duration_s": a.duration_s, "seed": a.seed, "supervisor_exit": rc, "loop_s": run_s,
        "load_1m_start": load0, "load_1m_end": load1, "cpus": os.cpu_count(),
        "frames": len(rows), "fps": fps,
        "faults_injected": len(results), "faults_survived": sum(r["survived"] for r in results),
        "time_not_tracking_s": not_tracking_frames / fps if fps else None, "not_tracking_frames": not_tracking_frames,
        "misaligned_frames": sum(1 for r in after if fr.misaligned(r)),
        "misaligned_leave_vanish": soak_eval.leave_vanish(injected, after),
        "records_lost": sum(c["lost"] for c in comp.values()), "completeness": comp, "growth": growth,
        "faults": results,
        "max_fd_growth": max((g["fd_growth"] for g in growth.values()), default=None),
        "max_rss_growth_kb": max((g["rss_growth_kb"] for g in growth.values()), default=None),
    }
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    with open(os.path.join(out, "faults.csv"), "w") as f:
        w = csv.writer(f)
        w.writerow(["at_s", "kind", "service", "survived", "recovered_ms", "misaligned", "note"])
        for r in results:
            w.writerow([r["at_s"], r["kind"], r["service"] or "", int(r["survived"]),
                        "" if r["recovered_ms"] is None else f"{r['recovered_ms']:.0f}", r["misaligned"], r["note"]])
    text = table(summary, results, run_s, a.seed, fps, len(rows), rc, load0, load1)
    print(text, flush=True)
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(text + "\n")
    timeline(os.path.join(out, "timeline.png"), rows, injected, results, samples, summary, a.seed,
             rows[0]["wall"] if rows else rig_t0)
    if a.check:
        problems = check(rc, results, summary, a.max_lost_fraction)
        if problems:
            log("CHECK FAILED: " + "; ".join(problems))
            sys.exit(1)
        log("check passed")


if __name__ == "__main__":
    main()

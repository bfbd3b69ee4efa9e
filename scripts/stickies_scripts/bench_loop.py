"""scripts/bench-loop: the real-time loop at several camera rates, ONE table
of metrics (rows) by rate (columns); the metrics: scripts/bench-loop."""
import argparse
import json
import os
import signal
import subprocess
import sys
import threading
import time

from . import cli, instance, lcmlog, procs

STAGES = ["capture", "surface_in", "surface", "fiducial_in", "fiducial", "controller_in", "controller",
          "projector", "capture_to_command"]
SERVICES = ["rig-sim", "capture", "surface-tracker", "fiducial-tracker", "controller", "projector"]
PROCS = SERVICES + ["lcm-logger", "supervisor"]
DEFAULT_INSTANCE = 87  # ports 7841, 7842 (+2 a rate)


def log(msg):
    print(f"bench-loop: {msg}", file=sys.stderr, flush=True)


def sampler(sup, samples, stop):
    """(monotonic time, {pid: (program, cpu ticks)}) of the supervisor and its children every 0.2 s."""
    names = {}
    while not stop.is_set():
        t = time.monotonic()
        row = {}
        for pid in [sup.pid] + procs.children(sup.pid):
            try:
                if not names.get(pid, "").startswith(tuple(PROCS)):  # "sh" until the delayed projector execs
                    av = procs.argv(pid)
                    if av is None:
                        continue
                    names[pid] = procs.program_name(av)
                row[pid] = (names[pid], procs.cpu_ticks(pid), procs.wakeups(pid))
            except OSError:
                pass
        samples.append((t, row))
        stop.wait(0.2)


def cpu_table(samples, hz):
    """({name: (utime+stime)/wall %}, {name: wake-ups/s}, window s) per process name over rig_sim's steady
    window (its life minus 1 s and 0.4 s); wake-ups are voluntary context switches of all its threads."""
    rig = [t for t, row in samples if any(v[0] == "rig-sim" for v in row.values())]
    if len(rig) < 2:
        return {}, {}, 0.0
    t0, t1 = rig[0] + 1.0, rig[-1] - 0.4
    if t1 - t0 < 0.5:
        t0, t1 = rig[0], rig[-1]
    first, last = {}, {}
    for t, row in samples:
        if t < t0 or t > t1:
            continue
        for pid, (n, k, w) in row.items():
            first.setdefault(pid, (t, n, k, w))
            last[pid] = (t, n, k, w)
    cpu, wake = {}, {}
    for pid, (ta, n, ka, wa) in first.items():
        tb, _, kb, wb = last[pid]
        if tb - ta > 0.2:
            n = last[pid][1]
            cpu[n] = cpu.get(n, 0.0) + 100.0 * (kb - ka) / hz / (tb - ta)
            wake[n] = wake.get(n, 0.0) + (wb - wa) / (tb - ta)
    return cpu, wake, t1 - t0


def delayed_projector_config(config, camera_ring, path):
    """`config` with the projector started once the rig's camera ring exists (+ 0.2 s), written to `path`.

    Work-around (docs/realtime.md): in realtime the rig does not wait for the
    projector's start-up state; the projector stops repeating it at its first
    command, which comes before the rig (slow to construct) listens, and the
    loop then stays BLANK. Started later, its first announcement reaches the running rig.
    """
    with open(config) as f:
        text = f.read().splitlines()
    n = 0
    for j, line in enumerate(text):
        if "name: projector," in line and '"${bin}/stickies-projector"' in line:
            text[j] = line.replace('argv: ["${bin}/stickies-projector"]',
                                   f'argv: ["/bin/sh", "-c", "i=0; while [ ! -e /dev/shm{camera_ring} ] && [ $i -lt 600 ]; '
                                   f'do sleep 0.05; i=$((i+1)); done; sleep 0.2; exec \\"$0\\" \\"$@\\"", '
                                   '"${bin}/stickies-projector"]')
            n += text[j] != line
    if n != 1:
        sys.exit(f"bench-loop: no projector service line to delay in {config} (use --no-projector-wait)")
    with open(path, "w") as f:
        f.write("\n".join(text) + "\n")
    return path


def fmt(v, nd=3):
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.{nd}f}"
    return str(v)


def metric_rows():
    """(name, getter of a result) of every table row; names and order only grow at the end."""
    rows = [("exit", lambda r: r["exit"]),
            ("achieved_fps", lambda r: fmt(r["achieved_fps"], 1)),
            ("frames", lambda r: r.get("frames")),
            ("tracked", lambda r: r.get("tracked_frames")),
            ("dropped", lambda r: r.get("dropped_frames")),
            ("lost", lambda r: r.get("lost_frames")),
            ("missing", lambda r: r.get("missing_seqs"))]
    for st in STAGES:
        for p in ["p50", "p99", "max"]:
            rows.append((f"lat_{st}_{p}_ms",
                         lambda r, st=st, p=p: fmt(((r.get("latency_ms") or {}).get(st) or {}).get(p))))
    for pr in PROCS:
        rows.append((f"cpu_{pr.replace('-', '_')}_pct", lambda r, pr=pr: fmt(r["cpu_pct"].get(pr), 1)))
    rows.append(("cpu_pipeline_pct", lambda r: fmt(sum(r["cpu_pct"].get(p, 0.0) for p in SERVICES[1:]), 1)))
    rows.append(("cpu_all_pct", lambda r: fmt(sum(r["cpu_pct"].values()), 1)))
    rows.append(("load_1m_start", lambda r: fmt(r["load_1m_start"], 2)))
    rows.append(("load_1m_end", lambda r: fmt(r["load_1m_end"], 2)))
    # Heap allocations per frame over each service's steady window (report.json
    # "services", from the heartbeats' heap_allocs; docs/analyze.md).
    for pr in SERVICES:
        name = pr.replace('-', '_')
        rows.append((f"allocs_per_frame_{name}",
                     lambda r, name=name: fmt((((r.get("services") or {}).get(name) or {}).get("steady") or {})
                                              .get("allocations_per_frame"), 4)))
    rows.append(("tracking_phase", lambda r: r.get("tracking_phase_frames")))
    rows.append(("misaligned_shown", lambda r: r.get("misaligned_shown_frames")))
    rows.append(("log_records_missing", lambda r: r.get("log_records_missing")))
    for key, label in [("alignment_px", "alignment"), ("alignment_shown_px", "alignment_shown")]:
        for p in ["p50", "p95"]:
            rows.append((f"{label}_{p}_px", lambda r, key=key, p=p: fmt((r.get(key) or {}).get(p), 2)))
    # Wake-ups (voluntary context switches, all threads) per camera frame in
    # the CPU window: how many times a frame makes each process sleep and wake.
    for pr in PROCS:
        rows.append((f"wakeups_per_frame_{pr.replace('-', '_')}", lambda r, pr=pr: wakeups_per_frame(r, [pr])))
    rows.append(("wakeups_per_frame_pipeline", lambda r: wakeups_per_frame(r, SERVICES[1:])))
    return rows


def wakeups_per_frame(r, names):
    """Summed wake-ups a second of `names` over the achieved frame rate, "-" when not measured."""
    w = r.get("wakeups_per_s") or {}
    if not r.get("achieved_fps") or not any(n in w for n in names):
        return "-"
    return fmt(sum(w.get(n, 0.0) for n in names) / r["achieved_fps"], 1)


def run_rate(i, fps, a, n_rates):
    tag = f"{fps:g}".replace(".", "_")
    out = os.path.join(a.out, f"fps{tag}")
    subprocess.run(["rm", "-rf", out], check=True)
    os.makedirs(out)
    sets = [f"rig.camera_fps={fps:g}", f"run.duration_s={a.duration_s:g}", f"run.out={out}"] + a.sets
    inst = instance.resolve(a.bin, a.config, a.instance + i, ["rig.clock=realtime"] + sets)
    sets = [inst.set, "rig.clock=realtime"] + sets
    config = a.config
    if not a.no_projector_wait:
        config = delayed_projector_config(a.config, inst.camera_ring, os.path.join(out, "bench.yaml"))
    cmd = [os.path.join(a.bin, "stickies-supervisor"), "--no-analyze", "--config", config]
    for s in sets:
        cmd += ["--set", s]
    if a.chrt > 0:
        cmd = ["chrt", "-f", str(a.chrt)] + cmd
    load0 = os.getloadavg()[0]
    log(f"[{i + 1}/{n_rates}] {fps:g} fps, {a.duration_s:g} s real time, ports {inst.port}/{inst.bulk_port}, "
        f"load {load0:.2f} -> {out}/ (supervisor output: {out}/supervisor.log)")
    samples, stop = [], threading.Event()
    t_start = time.monotonic()
    with open(os.path.join(out, "supervisor.log"), "w") as lf:
        sup = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=lf, stderr=subprocess.STDOUT)
        th = threading.Thread(target=sampler, args=(sup, samples, stop), daemon=True)
        th.start()
        try:
            last = -1
            while sup.poll() is None:
                el = int(time.monotonic() - t_start)
                if el != last and el % 2 == 0:
                    log(f"  {fps:g} fps: {el} s")
                    last = el
                time.sleep(0.1)
        except KeyboardInterrupt:
            sup.send_signal(signal.SIGINT)
            sup.wait()
            raise
        stop.set()
        th.join()
    rc = sup.returncode
    for shm in inst.shm_paths():  # the services leave their rings
        try:
            os.unlink(shm)
        except OSError:
            pass
    wall = time.monotonic() - t_start
    load1 = os.getloadavg()[0]
    # The analysis at normal priority, after the run (the supervisor would run it the same way).
    an = [os.path.join(a.bin, "stickies-analyze"), os.path.join(out, "loop.lcmlog"), "--config", config,
          "--out", out, "--log-level", "warn"]
    for s in sets:
        an += ["--set", s]
    with open(os.path.join(out, "analyze.log"), "w") as lf:
        arc = subprocess.run(an, stdin=subprocess.DEVNULL, stdout=lf, stderr=subprocess.STDOUT).returncode
    if arc != 0:
        log(f"  stickies-analyze exited {arc}: {out}/analyze.log")
    cpu, wake, window = cpu_table(samples, os.sysconf("SC_CLK_TCK"))
    rep_path = os.path.join(out, "report.json")
    rep = None
    if os.path.exists(rep_path):
        with open(rep_path) as f:
            rep = json.load(f)
    if rc != 0 or rep is None:
        log(f"  supervisor exited {rc}" + ("" if rep else ", no report.json") + f"; tail of {out}/supervisor.log:")
        with open(os.path.join(out, "supervisor.log")) as lf:
            sys.stderr.write("".join(lf.readlines()[-15:]))
    r = {"fps": fps, "exit": rc, "wall_s": wall, "cpu_window_s": window, "load_1m_start": load0,
         "load_1m_end": load1, "cpu_pct": cpu, "wakeups_per_s": wake,
         "achieved_fps": lcmlog.rate_hz(os.path.join(out, "loop.lcmlog"), "STICKIES_SIM_CAMERA")}
    if rep:
        for k in ["frames", "tracked_frames", "dropped_frames", "lost_frames", "missing_seqs",
                  "tracking_phase_frames", "misaligned_shown_frames"]:
            v = rep.get(k)
            r[k] = len(v) if isinstance(v, list) else v
        r["log_records_missing"] = (rep.get("log") or {}).get("records_missing_total")
        r["alignment_px"] = rep.get("alignment_rms_px", {})
        r["alignment_shown_px"] = rep.get("alignment_shown_px", {})
        r["latency_ms"] = rep.get("latency_ms", {})
        r["services"] = rep.get("services", {})
    log(f"  done in {wall:.1f} s + analysis (exit {rc}): {r.get('frames')} frames, {r.get('dropped_frames')} dropped, "
        f"capture_to_command p50 {((r.get('latency_ms') or {}).get('capture_to_command') or {}).get('p50')} ms")
    return r


def main(args=None):
    ap = argparse.ArgumentParser(prog="scripts/bench-loop")
    cli.add_version(ap)
    cli.add_duration_s(ap, 10.0, "real time per rate", old=[("--seconds", 1.0)])
    ap.add_argument("--fps", default="400,750,1000")
    ap.add_argument("--out", default="out/bench-loop")
    cli.add_bin_dir(ap)
    ap.add_argument("--config", default="configs/sim.yaml")
    ap.add_argument("--instance", type=int, default=None,
                    help=f"run.instance of the first rate, +1 a rate (default {DEFAULT_INSTANCE})")
    ap.add_argument("--port", type=int, default=None, help="the first rate's control port (instead of --instance)")
    ap.add_argument("--no-transport", action="store_true")
    ap.add_argument("--no-projector-wait", action="store_true")
    ap.add_argument("--chrt", type=int, default=0, help="run the loop under chrt -f PRIO (SCHED_FIFO, inherited)")
    ap.add_argument("--set", action="append", default=[], dest="sets")
    a = ap.parse_args(args)
    if a.instance is None:
        a.instance = instance.from_port(a.port) if a.port is not None else DEFAULT_INSTANCE
    rates = [float(x) for x in a.fps.split(",") if x.strip()]
    os.makedirs(a.out, exist_ok=True)
    results = [run_rate(i, fps, a, len(rates)) for i, fps in enumerate(rates)]

    header = ["metric"] + [f"{r['fps']:g}fps" for r in results]
    lines = [f"# bench-loop: realtime, {a.duration_s:g} s per rate, {a.config}"
             f"{', SCHED_FIFO ' + str(a.chrt) if a.chrt > 0 else ''}, "
             f"{time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}, {os.cpu_count()} CPUs"]
    lines.append(f"{header[0]:<28}" + "".join(f"{h:>12}" for h in header[1:]))
    for name, f in metric_rows():
        lines.append(f"{name:<28}" + "".join(f"{fmt(f(r)):>12}" for r in results))
    table = "\n".join(lines)
    print(table, flush=True)
    with open(os.path.join(a.out, "table.txt"), "w") as f:
        f.write(table + "\n")
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(results, f, indent=1)

    if not a.no_transport:
        exe = os.path.join(a.bin, "stickies-bench-transport")
        if os.path.exists(exe):
            log("transport microbenchmark (stickies-bench-transport --count 2000)")
            port = instance.resolve(a.bin, a.config, a.instance + len(rates)).port
            t = subprocess.run([exe, "--count", "2000", "--port", str(port)],
                               stdin=subprocess.DEVNULL, capture_output=True, text=True)
            print(t.stdout, end="", flush=True)
            sys.stderr.write(t.stderr)
            with open(os.path.join(a.out, "transport.txt"), "w") as f:
                f.write(t.stdout)
        else:
            log(f"{exe} not built: no transport table")
    sys.exit(0 if all(r["exit"] == 0 for r in results) else 1)


if __name__ == "__main__":
    main()

"""scripts/faults: the supervisor's fault matrix, one real-time run per fault
(the columns: fault_eval.py; the faults: scripts/faults)."""
import argparse
import json
import os
import signal
import subprocess
import sys
import time

from . import cli, fault_eval, frames, instance, lcmlog, lcmtypes, procs, supervision

PIPELINE = ["capture", "surface_tracker", "fiducial_tracker", "controller", "projector"]
ALL = ([f"kill9_{s}" for s in PIPELINE] + [f"stop_{s}" for s in PIPELINE] +
       ["stop_fast", "crashloop", "reinit_user", "leave"])
GOALS = {"kill9": ("resume_ms", 100.0, "tracking again < 100 ms"),
         "stop": ("detect_ms", 50.0, "hang detected < 50 ms"),
         "crashloop": ("detect_ms", 10.0, "SAFE < 10 ms after the limit"),
         "reinit": ("resume_ms", 50.0, "re-initialised < 50 ms"),
         "leave": ("resume_ms", 50.0, "re-initialised < 50 ms of visible")}
COLUMNS = ["fault", "detect_ms", "restart_ms", "listen_ms", "resume_ms", "misaligned", "in_0.5s", "base_1s", "how",
           "goal", "met"]
DEFAULT_INSTANCE = 97  # ports 7861, 7862 (+2 a fault)


def log(msg):
    print(f"faults: {msg}", file=sys.stderr, flush=True)


def victim(name):
    """The service a fault hits (None: no process is hit)."""
    if name in ("reinit_user", "leave"):
        return None
    return {"stop_fast": "surface_tracker", "crashloop": "controller"}.get(name) or name.split("_", 1)[1]


def leave_csv(path, at_s, away_s, hold_s):
    t0 = at_s - hold_s
    with open(path, "w") as f:
        f.write("t_s,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg\n0,0,0,0,0,0,0\n")
        f.write(f"{t0},0,0,0,0,0,0\n{t0 + 1e-4},1000,0,0,0,0,0\n{t0 + away_s - 1e-4},1000,0,0,0,0,0\n")
        f.write(f"{t0 + away_s},0,0,0,0,0,0\n1000,0,0,0,0,0,0\n")


def wait_tracking(logpath, types, sup, timeout):
    """Until a supervisor_t in the growing loop.lcmlog says TRACKING (False: not within timeout, or it ended)."""
    tail = lcmlog.Tail(logpath)
    t0 = time.time()
    while time.time() - t0 < timeout and sup.poll() is None:
        if supervision.tracking(tail.poll(), types):
            return True
        time.sleep(0.02)
    return False


def goal(name, row):
    kind = "reinit" if name == "reinit_user" else name.split("_")[0]
    key, bound, text = GOALS.get(kind, (None, None, ""))
    v = row.get(key) if key else None
    return text, "-" if v is None else ("yes" if v <= bound else "no")


def fmt(v):
    return "-" if v is None else (f"{v:.0f}" if isinstance(v, float) else str(v))


def table(results):
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(fmt(r[c]) for c in COLUMNS) + " |" for r in results]
    return "\n".join(lines)


def inject(name, sup, inst, a):
    """Injects fault `name` into the running loop; (its wall time or None, a note)."""
    kind = name.split("_")[0]
    if kind in ("kill9", "stop") or name == "crashloop":
        svc = victim(name)
        pid = procs.find_service(svc, inst.set)
        if pid is None:
            return None, f"no pid for {svc}"
        t_fault = time.time()
        os.kill(pid, signal.SIGSTOP if kind == "stop" else signal.SIGKILL)
        if name == "crashloop":
            # Kill each new controller as soon as it runs until SAFE.
            t_end = time.time() + 10.0
            while time.time() < t_end and sup.poll() is None:
                time.sleep(0.01)
                p = procs.find_service(svc, inst.set)
                if p and p != pid:
                    t_fault = time.time()
                    os.kill(p, signal.SIGKILL)
                    pid = p
        return t_fault, ""
    if name == "reinit_user":
        t_fault = time.time()
        subprocess.run([os.path.join(a.bin, "stickies-supervisor"), "--reinit", "--config", a.config,
                        "--set", inst.set], check=False, stdout=subprocess.DEVNULL)
        return t_fault, ""
    return None, ""


def run_one(i, name, a, types):
    out = os.path.join(a.out, name)
    subprocess.run(["rm", "-rf", out], check=True)
    os.makedirs(out)
    inst = instance.resolve(a.bin, a.config, a.instance + i, a.sets)
    sets = [inst.set, "rig.clock=realtime", f"run.duration_s={a.duration_s}", f"run.out={os.path.abspath(out)}",
            f"rig.motion={a.motion}"]
    if name == "stop_fast":
        sets += ["heartbeat.period_s=0.01", "supervisor.liveness_timeout_s=0.05", "supervisor.startup_grace_s=1.5",
                 "supervisor.hang_after_ms=0"]
    if name == "leave":
        traj = os.path.join(out, "leave.csv")
        leave_csv(traj, 2.5, 0.5, 0.5)
        sets += [f"rig.trajectory={os.path.abspath(traj)}", "rig.hold_s=0.5"]
    sets += a.sets
    argv = [os.path.join(a.bin, "stickies-supervisor"), "--config", a.config, "--log-level", "info"]
    for s in sets:
        argv += ["--set", s]
    log(f"{name}: running ({a.duration_s:g} s real time, ports {inst.port}/{inst.bulk_port})")
    with open(os.path.join(out, "supervisor.log"), "w") as lf:
        sup = subprocess.Popen(argv, stdout=lf, stderr=subprocess.STDOUT)
    note, t_fault = "", None
    try:
        if not wait_tracking(os.path.join(out, "loop.lcmlog"), types, sup, 30):
            note = "never tracked"
        elif name != "leave":
            time.sleep(2.0)  # past every service's startup grace (3 s from its start)
            t_fault, note = inject(name, sup, inst, a)
        sup.wait(timeout=a.duration_s + 60)
    except subprocess.TimeoutExpired:
        sup.kill()
        sup.wait()
        note = "supervisor did not finish"
    run = supervision.read_log(os.path.join(out, "loop.lcmlog"), types)
    csvp = os.path.join(out, "frames.csv")
    rows = frames.read(csvp) if os.path.exists(csvp) else []
    row = {"fault": name}
    row.update(fault_eval.evaluate(name, victim(name), t_fault, rows, run, sup.returncode))
    row["note"] = note
    row["goal"], row["met"] = goal(name, row)
    return row


def main(args=None):
    ap = argparse.ArgumentParser(prog="scripts/faults")
    cli.add_version(ap)
    ap.add_argument("--only", default=",".join(ALL))
    ap.add_argument("--out", default="out/faults")
    cli.add_bin_dir(ap)
    ap.add_argument("--config", default="configs/sim.yaml")
    ap.add_argument("--instance", type=int, default=None,
                    help=f"run.instance of the first fault, +1 a fault (default {DEFAULT_INSTANCE})")
    ap.add_argument("--port", type=int, default=None, help="the first fault's control port (instead of --instance)")
    cli.add_duration_s(ap, 6.0, "real time per fault", old=[("--seconds", 1.0)])
    ap.add_argument("--motion", default="static",
                    help="rig.motion of every run (static: a sheet held still; a moving sheet cannot be re-initialised)")
    ap.add_argument("--set", action="append", default=[], dest="sets")
    a = ap.parse_args(args)
    if a.instance is None:
        a.instance = instance.from_port(a.port) if a.port is not None else DEFAULT_INSTANCE
    faults = [f for f in a.only.split(",") if f]
    for f in faults:
        if f not in ALL:
            sys.exit(f"faults: unknown fault '{f}' (known: {', '.join(ALL)})")
    os.makedirs(a.out, exist_ok=True)
    types = lcmtypes.load(a.bin)
    results = []
    for i, name in enumerate(faults):
        row = run_one(i, name, a, types)
        results.append(row)
        log(f"{name}: {row}")
    text = table(results)
    print(text)
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(text + "\n")
    with open(os.path.join(a.out, "faults.json"), "w") as f:
        json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()

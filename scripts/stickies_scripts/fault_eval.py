"""What one fault of scripts/faults did, from the run's frames (frames.csv
rows, frames.py) and the supervisor's states (supervision.Status): inputs
in, the table's figures out. Times are seconds since the epoch; figures in ms.

  detect_ms   fault -> the supervisor noticed: its first state with the child's
              exit (kill9) or hang (stop); its first initialisation request
              (reinit_user; leave: after the sheet left)
  restart_ms  fault -> the new process RUNNING (its first heartbeat)
  listen_ms   the new process' exec -> its first heartbeat, as the supervisor
              measured it: no message carries the exec time (child_status_t is
              published after all of a restart's children started, tens of ms
              late under load), so this one figure is its log line
  resume_ms   fault (or the sheet visible again) -> 20 consecutive good frames
              after the first bad one; 0 = none bad within 1 s
  misaligned  frames shown misaligned after it; in_0.5s: in its first 0.5 s;
              base_1s: in the 1 s before it
"""
from . import frames as fr
from .supervision import C_BACKOFF, C_EXITED, C_RUNNING, SAFE

SLACK_S = 0.0005   # a state published within this before the fault still counts as after it
RESUME_RUN = 20    # consecutive good frames that make "aligned again"
RESUME_WITHIN_S = 1.0  # a fault whose first bad frame is later than this did not misalign anything


def shown_between(rows, t0, t1):
    """Frames exposed in [t0, t1) that showed content misaligned."""
    return sum(1 for r in rows if t0 <= r["wall"] < t1 and r["shown"])


def resume_after(rows, t):
    """(ms from t to RESUME_RUN consecutive good frames after the first bad one or None, frames shown misaligned)."""
    after = [r for r in rows if r["wall"] >= t]
    if not after:
        return None, 0
    misaligned = sum(1 for r in after if r["shown"])
    first_bad = next((i for i, r in enumerate(after) if not fr.good(r)), None)
    if first_bad is None or after[first_bad]["wall"] - t > RESUME_WITHIN_S:
        return 0.0, misaligned
    for j in range(first_bad, len(after) - RESUME_RUN):
        if all(fr.good(r) for r in after[j:j + RESUME_RUN]):
            return (after[j]["wall"] - t) * 1000.0, misaligned
    return None, misaligned


def _child_before(statuses, svc, t):
    last = None
    for s in statuses:
        if s.t >= t - SLACK_S:
            break
        last = s.children.get(svc, last)
    return last


def _after(statuses, t):
    return [s for s in statuses if s.t >= t - SLACK_S]


def exit_seen(statuses, svc, t, hung=False):
    """The first state from t on in which `svc` is no longer the process that ran before (a hang when `hung`)."""
    before = _child_before(statuses, svc, t)
    for s in _after(statuses, t):
        c = s.children.get(svc)
        if c is None:
            continue
        gone = (c.state != C_RUNNING or (before is not None and (c.restarts > before.restarts or c.pid != before.pid)))
        if gone and (not hung or c.last_exit.startswith("hung")):
            return s
    return None


def _new_process(statuses, svc, t):
    """(state, child) from t on in which `svc` is a process other than the one before t."""
    before = _child_before(statuses, svc, t)
    old_pid = before.pid if before else 0
    for s in _after(statuses, t):
        c = s.children.get(svc)
        if c is not None and c.pid not in (0, old_pid):
            yield s, c


def running_again(statuses, svc, t):
    """The first state from t on with a new `svc` process RUNNING."""
    return next((s for s, c in _new_process(statuses, svc, t) if c.state == C_RUNNING), None)


def listen_after_exec(statuses, svc, t):
    """ms from the start of the first new `svc` process after t to its first heartbeat (child_status_t
    start_utime and last_heartbeat_utime of the first state that has both), None when not seen."""
    for _, c in _new_process(statuses, svc, t):
        if c.start_t > 0 and c.heartbeat_t >= c.start_t:
            return (c.heartbeat_t - c.start_t) * 1000.0
    return None


def init_requested(init_requests, t):
    """The time of the supervisor's first initialisation request from t on (mode_t MODE_INIT), None if none."""
    return next((r for r in init_requests if r >= t - SLACK_S), None)


def safe_after_last_exit(statuses, svc):
    """ms from the last exit of `svc` seen before SAFE to SAFE, None without both."""
    safe = next((s for s in statuses if s.state == SAFE), None)
    if safe is None:
        return None
    last_exit, prev = None, None
    for s in statuses:
        if s.t > safe.t:
            break
        c = s.children.get(svc)
        if c is not None and c.state in (C_BACKOFF, C_EXITED) and (prev is None or prev.state != c.state or
                                                                   c.restarts != prev.restarts):
            last_exit = s
        prev = c if c is not None else prev
    return None if last_exit is None else (safe.t - last_exit.t) * 1000.0


def how(init_requests, resumed, rc):
    """resume / re-init (n attempts) / SAFE, as the table writes it."""
    n = len(init_requests)
    text = ", ".join(x for x in ["resume" if resumed else "", f"re-init ({n} attempts)" if n else ""] if x) or "-"
    return text + (", SAFE (exit 3)" if rc == 3 else "")


def evaluate(name, victim, t_fault, rows, run, rc, leave_at_s=2.5, back_at_s=3.0):
    """The figures of fault `name` (kill9_S, stop_S, stop_fast, crashloop, reinit_user, leave).

    victim: the service hit (None for reinit_user and leave); t_fault: when it
    was injected (None: not injected; leave's time comes from the frames: the
    sheet goes at rig time leave_at_s and is back at back_at_s); run: the
    supervision.RunLog; rc: the supervisor's exit code.
    """
    statuses = run.statuses
    row = {"detect_ms": None, "restart_ms": None, "listen_ms": None, "resume_ms": None, "misaligned": None,
           "in_0.5s": None, "base_1s": None, "how": ""}
    kind = name.split("_")[0]
    if name == "crashloop":
        row["detect_ms"] = safe_after_last_exit(statuses, victim)
        safe = any(s.state == SAFE for s in statuses)
        row["how"] = f"SAFE (exit {rc})" if safe else f"no SAFE (exit {rc})"
        return row
    if t_fault is None and name != "leave":
        return row
    if name == "leave":
        back = fr.first_at(rows, back_at_s)
        if back is not None:
            row["resume_ms"], row["misaligned"] = resume_after(rows, back)
            gone = fr.first_at(rows, leave_at_s, back)
            row["in_0.5s"] = shown_between(rows, gone, gone + 0.5)
            row["base_1s"] = shown_between(rows, gone - 1.0, gone)
        gone = fr.first_at(rows, leave_at_s)
        lost = init_requested(run.init_requests, gone) if gone is not None else None
        if lost is not None:
            row["detect_ms"] = (lost - gone) * 1000.0
    else:
        if name == "reinit_user":
            d = init_requested(run.init_requests, t_fault)
        else:
            d = exit_seen(statuses, victim, t_fault, hung=kind == "stop")
            d = d.t if d is not None else None
        if d is not None:
            row["detect_ms"] = (d - t_fault) * 1000.0
        if victim:
            r = running_again(statuses, victim, t_fault)
            if r is not None:
                row["restart_ms"] = (r.t - t_fault) * 1000.0
            row["listen_ms"] = listen_after_exec(statuses, victim, t_fault)
        if rows:
            row["resume_ms"], row["misaligned"] = resume_after(rows, t_fault)
            row["in_0.5s"] = shown_between(rows, t_fault, t_fault + 0.5)
            row["base_1s"] = shown_between(rows, t_fault - 1.0, t_fault)
    row["how"] = how(run.init_requests, run.resumed, rc)
    return row

"""The soak's figures (scripts/soak), inputs in, figures out: the seeded
fault schedule, whether each fault was survived, memory and fd growth per
service, and how much of what the services published the loggers recorded.
"""
import glob
import math
import os
import random
import struct

from . import frames as fr

PIPELINE = ["capture", "surface_tracker", "fiducial_tracker", "controller", "projector"]
TRACKERS = ["surface_tracker", "fiducial_tracker"]
KINDS = ([("kill9", s) for s in PIPELINE] + [("stop", s) for s in PIPELINE] +
         [("ring_full", s) for s in TRACKERS] + [("drop", s) for s in PIPELINE] +
         [("delay", s) for s in PIPELINE] + [("camera_gone", "capture")] * 2 + [("leave", None)] * 3)
DURATION_S = {"ring_full": 0.3, "drop": 1.0, "delay": 1.0, "camera_gone": 0.5, "leave": 0.5}


def schedule(seed, first_s, run_s, gap_lo, gap_hi):
    """The faults of a soak: {kind, service, at_s (rig time), dur_s}, seeded."""
    rng = random.Random(seed)
    out, t = [], first_s
    while True:
        kind, svc = rng.choice(KINDS)
        if t + 4.0 > run_s:
            break
        dur = DURATION_S.get(kind, 0.0)
        out.append({"kind": kind, "service": svc, "at_s": round(t, 3), "dur_s": dur})
        t += dur + rng.uniform(gap_lo, gap_hi)
    return out


def trajectory_csv(sched, hold_s, run_s):
    """The rig trajectory: the sheet still, away (1 m to the right) during each leave."""
    text = "t_s,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg\n0,0,0,0,0,0,0\n"
    for ev in sched:
        if ev["kind"] == "leave":
            t0 = ev["at_s"] - hold_s
            text += f"{t0:.4f},0,0,0,0,0,0\n{t0 + 1e-4:.4f},1000,0,0,0,0,0\n"
            text += f"{t0 + ev['dur_s'] - 1e-4:.4f},1000,0,0,0,0,0\n{t0 + ev['dur_s']:.4f},0,0,0,0,0,0\n"
    return text + f"{run_s + 100:.1f},0,0,0,0,0,0\n"


def survival(injected, rows):
    """Per injected fault (in the order they happened): survived, recovered_ms, misaligned frames."""
    results = []
    for i, rec in enumerate(injected):
        t0 = rec["wall"]
        t_end = t0 + rec["dur_s"]
        t_next = injected[i + 1]["wall"] if i + 1 < len(injected) else math.inf
        # Survival is judged on the frames exposed up to 0.1 s before the next
        # fault: a frame exposed just before a kill never gets its command,
        # and that belongs to the next fault.
        full = [r for r in rows if t0 <= r["wall"] < t_next]
        win = [r for r in full if r["wall"] < t_next - 0.1]
        bad_i = next((k for k, r in enumerate(win) if not fr.good(r)), None)
        note = rec["note"]
        if t_next - t_end < 1.0:
            note = (note + "; " if note else "") + "the next fault < 1 s after this one"
        res = {"kind": rec["kind"], "service": rec["service"], "at_s": rec["at_s"], "note": note,
               "misaligned": sum(1 for r in full if fr.misaligned(r)), "survived": False, "recovered_ms": None}
        if not win:
            res["note"] = res["note"] or "no frames after the fault"
        elif bad_i is None:
            res["survived"], res["recovered_ms"] = True, 0.0
        else:
            for j in range(bad_i, len(win) - 19):
                if all(fr.good(r) for r in win[j:j + 20]):
                    res["survived"] = True
                    res["recovered_ms"] = max(0.0, (win[j]["wall"] - t_end) * 1000.0)
                    break
        results.append(res)
    return results


def leave_vanish(injected, after):
    """Leave faults whose vanishing frame (within 20 ms) was misaligned: misaligned by construction."""
    n = 0
    for rec in injected:
        if rec["kind"] == "leave":
            v = [r for r in after if rec["wall"] - 0.001 <= r["wall"] < rec["wall"] + 0.02 and fr.misaligned(r)]
            n += min(1, len(v))
    return n


def growth(samples, first_good):
    """RSS and fd growth of the longest-lived process of each service; samples: (wall, pid, name, rss_kb, fds)."""
    by_pid = {}
    for w, p, n, rss, fds in samples:
        by_pid.setdefault(p, []).append((w, n, rss, fds))
    out = {}
    for p, ss in by_pid.items():
        n = ss[-1][1]
        # Past start-up: 3 s after the process' first sample and 1 s after the
        # loop first tracked (the rig maps its rings and the trackers their
        # templates once everyone is there); a leak keeps growing after that.
        base = max(ss[0][0] + 3.0, (first_good or 0.0) + 1.0)
        ss = [s for s in ss if s[0] >= base]
        if len(ss) < 2:
            continue
        life = ss[-1][0] - ss[0][0]
        g = out.get(n)
        if g is None or life > g["life_s"]:
            out[n] = {"pid": p, "life_s": round(life, 1), "rss_start_kb": ss[0][2], "rss_end_kb": ss[-1][2],
                      "rss_growth_kb": ss[-1][2] - ss[0][2], "rss_max_kb": max(s[2] for s in ss),
                      "fds_start": ss[0][3], "fds_end": ss[-1][3], "fd_growth": ss[-1][3] - ss[0][3]}
    return out


def published(counts_dir, url_port):
    """({channel: published}, counter files) of the services on the URL with `url_port`
    (services/support/publish_counts.h: a 256-byte URL, then 32 slots of a 56-byte name and a u64 count)."""
    counts, files = {}, 0
    for path in glob.glob(os.path.join(counts_dir, "*.counts")):
        with open(path, "rb") as f:
            data = f.read()
        if len(data) < 256:
            continue
        url = data[:256].split(b"\0")[0].decode(errors="replace")
        if f":{url_port}" not in url:
            continue
        files += 1
        for k in range(32):
            off = 256 + 64 * k
            if off + 64 > len(data):
                break
            name = data[off:off + 56].split(b"\0")[0].decode(errors="replace")
            cnt = struct.unpack_from("<Q", data, off + 56)[0]
            if name:
                counts[name] = counts.get(name, 0) + cnt
    return counts, files


def completeness(logged, pub, files):
    """Published against logged, per channel; logged: {channel: events} of the log."""
    chans = {}
    for ch in sorted(set(pub) | set(logged)):
        p, lg = pub.get(ch), logged.get(ch, 0)
        chans[ch] = {"published": p, "logged": lg, "lost": None if p is None else max(0, p - lg),
                     "extra": None if p is None else max(0, lg - p)}
    return {"counter_files": files, "channels": chans, "published": sum(pub.values()),
            "logged": sum(logged.get(c, 0) for c in pub), "lost": sum(c["lost"] or 0 for c in chans.values())}

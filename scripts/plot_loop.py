#!/usr/bin/python3
"""Figures of a closed-loop run from stickies-analyze's frames.csv (like the
paper's figures 15-18):

  corners_x.png  x of the upper-left surface and fiducial corners vs time, truth and tracked
  corners_y.png  the same for y
  rms.png        alignment RMS (truth: fiducial vs surface) at the exposures and as shown
                 (over each command's binary frames), and visual RMS (tracked) vs time
  stages.png     per-stage processing time, stacked, over 400 consecutive tracking frames

usage: /usr/bin/python3 scripts/plot_loop.py DIR   (DIR holds frames.csv; figures go there)
Exit 2 when matplotlib is missing (stickies-analyze warns and goes on).
"""
import csv
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("plot_loop.py: matplotlib is missing (apt-get install python3-matplotlib)", file=sys.stderr)
    sys.exit(2)

STAGES = [  # (csv column, label): the order of the pipeline
    ("capture_ms", "capture"),
    ("surface_in_ms", "-> surface tracker"),
    ("surface_ms", "surface tracking"),
    ("fiducial_in_ms", "-> fiducial tracker"),
    ("fiducial_ms", "fiducial tracking"),
    ("controller_in_ms", "-> controller"),
    ("controller_ms", "controller"),
    ("projector_ms", "-> projector (forward)"),
]


def num(s):
    try:
        v = float(s)
    except ValueError:
        return math.nan
    return v


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for k in rows[0].keys() if rows else []:
        cols[k] = [num(r[k]) for r in rows]
    return cols


def title_suffix(d):
    try:
        with open(os.path.join(d, "report.json")) as f:
            r = json.load(f)
        run = r.get("run", {})
        a = r.get("alignment_rms_px", {})
        parts = []
        if run.get("clock"):
            parts.append(str(run["clock"]))
        if run.get("camera_fps"):
            parts.append("%g fps" % run["camera_fps"])
        if a.get("p50") is not None:
            parts.append("alignment p50 %.2f px, p95 %.2f px" % (a["p50"], a["p95"]))
        s = r.get("alignment_shown_px", {})
        if s.get("p50") is not None:
            parts.append("as shown p50 %.2f, p95 %.2f" % (s["p50"], s["p95"]))
        return " (" + ", ".join(parts) + ")" if parts else ""
    except (OSError, ValueError):
        return ""


def shade_init(ax, c):
    """Grey background where the loop is not in the tracking phase."""
    t, tr = c["t_s"], c["tracking"]
    start = None
    for i in range(len(t)):
        if tr[i] != 1 and start is None:
            start = t[i]
        if (tr[i] == 1 or i == len(t) - 1) and start is not None:
            ax.axvspan(start, t[i], color="0.9", lw=0, zorder=0)
            start = None


def corners(c, axis, out, suffix):
    k = 0 if axis == "x" else 1
    fig, ax = plt.subplots(figsize=(10, 4.2))
    shade_init(ax, c)
    t = c["t_s"]
    a = "xy"[k]
    ax.plot(t, c["truth_surface_tl_" + a], color="tab:green", lw=2.2, alpha=0.45, label="surface (truth)")
    ax.plot(t, c["surface_tl_" + a], color="tab:green", lw=0.9, label="surface (tracked)")
    ax.plot(t, c["truth_fiducial_tl_" + a], color="tab:red", lw=2.2, alpha=0.45, label="fiducial (truth)")
    ax.plot(t, c["fiducial_tl_" + a], color="tab:red", lw=0.9, ls="--", label="fiducial (tracked)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("upper-left corner %s [camera px]" % a)
    ax.set_title("Upper-left corner, %s%s" % (a, suffix), fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def rms(c, out, suffix, threshold):
    fig, ax = plt.subplots(figsize=(10, 4.2))
    shade_init(ax, c)
    t = c["t_s"]
    ax.plot(t, c["alignment_rms"], color="tab:blue", lw=1.0, zorder=3, label="alignment RMS (truth, at the exposure)")
    shown = c.get("alignment_shown")  # absent in the frames.csv of older runs
    if shown:
        ax.plot(t, shown, color="tab:purple", lw=1.0, zorder=4,
                label="alignment RMS (truth, as shown: over the command's binary frames)")
    ax.plot(t, c["visual_rms"], color="tab:orange", lw=0.8, alpha=0.6, zorder=2, label="visual RMS (tracked corners)")
    if threshold:
        ax.axhline(threshold, color="k", lw=0.6, ls=":", label="gap threshold %g px" % threshold)
    vals = [v for v in c["alignment_rms"] + c["visual_rms"] + (shown or []) if not math.isnan(v)]
    if vals:
        s = sorted(vals)
        top = max(s[min(len(s) - 1, int(0.995 * len(s)))] * 1.3, (threshold or 0) * 1.5, 0.5)
        ax.set_ylim(0, top)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("RMS over corners [camera px]")
    ax.set_title("Alignment error" + suffix, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def stages(c, out, suffix, n=400):
    seq = c["seq"]
    ok = [c["tracking"][i] == 1 and all(not math.isnan(c[k][i]) for k, _ in STAGES) for i in range(len(seq))]
    # The longest run of consecutive complete tracking frames, up to n, from its middle.
    best, cur = (0, 0), None
    for i, g in enumerate(ok + [False]):
        if g and cur is None:
            cur = i
        if not g and cur is not None:
            if i - cur > best[1] - best[0]:
                best = (cur, i)
            cur = None
    lo, hi = best
    if hi - lo > n:
        mid = (lo + hi) // 2
        lo, hi = mid - n // 2, mid - n // 2 + n
    fig, ax = plt.subplots(figsize=(10, 4.2))
    if hi > lo:
        x = seq[lo:hi]
        ys = [c[k][lo:hi] for k, _ in STAGES]
        ax.stackplot(x, ys, labels=[l for _, l in STAGES], step="mid", linewidth=0)
        ax.set_xlim(x[0], x[-1])
        ax.legend(loc="upper left", fontsize=7, ncol=4)
        tot = sorted(sum(y[i] for y in ys) for i in range(len(x)))
        ax.set_ylim(0, tot[-1] * 1.35 if tot[-1] > 0 else 1)
        ax.set_title("Processing time per stage, %d consecutive tracking frames%s" % (hi - lo, suffix), fontsize=10)
    else:
        ax.text(0.5, 0.5, "no tracking frame with every stage timed", ha="center", transform=ax.transAxes)
        ax.set_title("Processing time per stage" + suffix)
    ax.set_xlabel("camera frame (seq)")
    ax.set_ylabel("time since exposure [ms]")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    if sys.argv[1:] == ["--version"]:
        with open(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "VERSION")) as f:
            print(os.path.basename(__file__), f.read().strip())
        return 0
    if sys.argv[1:] in (["--help"], ["-h"]):
        print(__doc__)
        return 0
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 1
    d = sys.argv[1]
    c = load(os.path.join(d, "frames.csv"))
    if not c:
        print("plot_loop.py: frames.csv has no rows", file=sys.stderr)
        return 1
    suffix = title_suffix(d)
    threshold = None
    try:
        with open(os.path.join(d, "report.json")) as f:
            threshold = json.load(f).get("gap_threshold_px")
    except (OSError, ValueError):
        pass
    corners(c, "x", os.path.join(d, "corners_x.png"), suffix)
    corners(c, "y", os.path.join(d, "corners_y.png"), suffix)
    rms(c, os.path.join(d, "rms.png"), suffix, threshold)
    stages(c, os.path.join(d, "stages.png"), suffix)
    print("plot_loop.py: corners_x.png corners_y.png rms.png stages.png in %s" % d)
    return 0


if __name__ == "__main__":
    sys.exit(main())

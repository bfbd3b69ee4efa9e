"""frames.csv of stickies-analyze (docs/analyze.md): one row a camera frame.

A row here: t_s (rig time), wall (the exposure's wall time, s since the
epoch), align (alignment_rms, px), fid (fiducial_err), track (the TRACK
command was in effect), shown (misaligned_shown: content shown > 2 px off).
A missing or unreadable number is NaN.
"""
import csv
import math

ALIGNED_PX = 2.0  # "aligned": alignment below this, in camera px


def _num(r, k):
    try:
        return float(r[k])
    except (KeyError, ValueError, TypeError):
        return math.nan


def read(path, with_wall_only=False):
    """The rows of frames.csv at `path` (only those with an exposure time when `with_wall_only`)."""
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.append({"t_s": _num(r, "t_s"), "wall": _num(r, "exposure_utime") / 1e6,
                         "align": _num(r, "alignment_rms"), "fid": _num(r, "fiducial_err"),
                         "track": r.get("track_cmd") == "1", "shown": r.get("misaligned_shown") == "1"})
    if with_wall_only:
        rows = [r for r in rows if math.isfinite(r["wall"])]
    return rows


def good(r):
    """Tracking and aligned: TRACK content, the fiducial tracked, alignment < 2 px."""
    return r["track"] and math.isfinite(r["fid"]) and r["align"] < ALIGNED_PX


def misaligned(r):
    """TRACK content while the alignment is 2 px or worse."""
    return r["track"] and math.isfinite(r["align"]) and r["align"] >= ALIGNED_PX


def first_at(rows, t_s, default=None):
    """The wall time of the first frame at rig time `t_s` or later."""
    return next((r["wall"] for r in rows if r["t_s"] >= t_s), default)

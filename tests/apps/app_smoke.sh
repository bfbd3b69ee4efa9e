#!/usr/bin/env bash
# ctest apps.*: one application (scripts/app NAME) for a short run on its own
# run.instance (LCM ports and shm names, util/run_instance.h), outputs under the build tree; checks that the
# observer video, the snapshots and the strip exist, the observer view is in
# colour, and the content stayed on the surface (the loop's true alignment
# error, fiducial vs surface corners, from the rig's ground truth; the
# content is warped by the same homography).
#   app_smoke.sh SOURCE_DIR BUILD_DIR NAME INSTANCE DURATION_S MAX_P95_PX [MAX_MISALIGNED_SHOWN]
set -euo pipefail
src=$1 build=$2 name=$3 instance=$4 duration=$5 max_p95=$6 max_shown=${7:-0}
export STICKIES_OUT_ROOT="$build/test-out/apps-$name" STICKIES_APP_NO_SETUP=1 STICKIES_BIN="$build/bin"
rm -rf "$STICKIES_OUT_ROOT"
cd "$src"
scripts/app "$name" --set run.duration_s="$duration" --set run.instance="$instance" \
  --set supervisor.startup_grace_s=30 --set supervisor.liveness_timeout_s=10
# (Lock-step: the result does not depend on speed, but on a 2-core machine at
# load 15 rig_sim took 5 s of wall time for 0.6 s of CPU to start, past the
# default 3 s grace, and was killed as hung: the liveness check is not what
# this test is about.)
out="$STICKIES_OUT_ROOT/apps/$name"
/usr/bin/python3 - "$out" "$max_p95" "$max_shown" <<'PY'
import glob, json, sys
from PIL import Image
out, max_p95, max_shown = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
bad = []
videos = glob.glob(f"{out}/observer.mp4") + glob.glob(f"{out}/observer.avi")
if not videos: bad.append("no observer video")
shots = glob.glob(f"{out}/observer_*.png")
if len(shots) < 2: bad.append(f"{len(shots)} observer snapshots")
for p in shots[:1]:
    im = Image.open(p)
    if im.mode != "RGB": bad.append(f"{p}: observer view not in colour ({im.mode})")
    else:
        px = im.convert("RGB").getdata()
        if sum(1 for r, g, b in px if max(r, g, b) - min(r, g, b) > 30) < 200: bad.append(f"{p}: no coloured content")
try: Image.open(f"{out}/strip.png")
except Exception as e: bad.append(f"strip.png: {e}")
r = json.load(open(f"{out}/report.json"))
a = r["alignment_rms_px"]
print(f"{out}: frames {r['frames']}, tracking phase {r['tracking_phase_frames']}, tracked {r['tracked_frames']}, "
      f"lost {r['lost_frames']}, misaligned shown {r['misaligned_shown_frames']}, alignment p50 {a['p50']:.2f} p95 {a['p95']:.2f} px")
# Lock-step: initialisation takes the first few frames (5 of 400 in every
# app's run); after it the fiducial is tracked on every frame.
if r["tracking_phase_frames"] < 0.95 * r["frames"]: bad.append(f"tracking phase {r['tracking_phase_frames']} of {r['frames']} frames")
if r["tracked_frames"] < r["tracking_phase_frames"]: bad.append(f"tracked {r['tracked_frames']} of {r['tracking_phase_frames']} tracking-phase frames")
if r["misaligned_shown_frames"] > max_shown: bad.append(f"{r['misaligned_shown_frames']} frames showed content more than 2 px off (bound {max_shown})")
if r["log"]["records_missing_total"] != 0: bad.append(f"the log misses records: {r['log']['records_missing']}")
if not a["p95"] <= max_p95: bad.append(f"alignment p95 {a['p95']:.2f} px > {max_p95} px: content not on the surface")
for b in bad: print("FAIL:", b)
sys.exit(1 if bad else 0)
PY

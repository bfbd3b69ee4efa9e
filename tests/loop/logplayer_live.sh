#!/usr/bin/env bash
# lcm-logplayer of a recorded log into a running (live) stickies-analyze
# gives the same report as the offline analysis of that log.
#   logplayer_live.sh BIN_DIR CONFIG WORK_DIR INSTANCE
# Records 0.5 s of the loop (run.instance INSTANCE: its own ports and shm
# names), analyses the log offline, plays it with lcm-logplayer into
# `stickies-analyze --live` on the ports of INSTANCE + 1, and compares every
# tracking and alignment field.
set -euo pipefail
bin=$1 config=$2 work=$3 instance=$4
rm -rf "$work"
mkdir -p "$work"
play_instance="run.instance=$((instance + 1))"
play=$("$bin/stickies-config" --config "$config" --set "$play_instance" lcm.url)
"$bin/stickies-supervisor" --config "$config" --no-analyze --log-level warn \
  --set "run.instance=$instance" --set run.duration_s=0.5 --set rig.observer_every=0 \
  --set "run.out=$work/rec"
"$bin/stickies-analyze" "$work/rec/loop.lcmlog" --out "$work/offline" --no-plot --log-level warn
# Multicast on a loaded 2-core VM can drop a datagram of the playback; a
# dropped message is a property of the machine, not of the analyser, so a
# mismatch is retried at a slower playback speed (the report must then be
# identical; three mismatches fail the test).
for speed in 1.0 0.5 0.25; do
  rm -rf "$work/live"
  "$bin/stickies-analyze" --live --set "$play_instance" --out "$work/live" \
    --no-plot --timeout-s 10 --log-level warn &
  live=$!
  trap 'kill $live 2>/dev/null || true' EXIT
  sleep 1
  lcm-logplayer --speed="$speed" --lcm-url="$play" "$work/rec/loop.lcmlog" >/dev/null
  wait $live
  trap - EXIT
  if /usr/bin/python3 - "$work/offline/report.json" "$work/live/report.json" "$speed" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
keys = ["frames", "tracked_frames", "dropped_frames", "lost_frames", "alignment_rms_px", "visual_rms_px",
        "tracking_rms_px", "gaps", "missing_seqs", "init"]
bad = [k for k in keys if a.get(k) != b.get(k)]
if a["frames"] != 200 or a["tracked_frames"] < 180:
    print(f"unexpected offline report: {a['frames']} frames, {a['tracked_frames']} tracking")
    sys.exit(2)
if bad:
    for k in bad:
        print(f"speed {sys.argv[3]}: {k}: offline {a.get(k)} != live {b.get(k)}")
    sys.exit(1)
print(f"live == offline at speed {sys.argv[3]}: {a['frames']} frames, alignment p50 {a['alignment_rms_px']['p50']:.3f} px")
PY
  then
    exit 0
  else
    rc=$?
    [ "$rc" -eq 2 ] && exit 1
  fi
done
echo "live analysis of the played log differs from the offline analysis at every speed" >&2
exit 1

#!/bin/sh
# The lock-step loop run by an unprivileged user (docs/reliability.md):
# as root, every process drops to nobody:nogroup with no supplementary groups
# (setpriv, util-linux) before the supervisor starts; otherwise it already is
# unprivileged. Shared memory (/dev/shm), LCM (UDP multicast, ttl=0) and the
# recording must work without privileges: the run must finish, record and
# track (>= 360 of the 400 frames analysed, >= 90 % of them tracked; 391 / 396 in a run at load 10).
#   unprivileged_loop.sh BIN_DIR CONFIG WORK INSTANCE   (run.instance: its own LCM ports and shm names)
set -eu
bin=$1 config=$2 work=$3 instance=$4
rm -rf "$work"
mkdir -p "$work"
chmod 777 "$work"
run=""
if [ "$(id -u)" = 0 ]; then
  run="setpriv --reuid=65534 --regid=65534 --clear-groups"
fi
$run "$bin/stickies-supervisor" --config "$config" \
  --set run.instance="$instance" \
  --set run.duration_s=1 --set "run.out=$work/run" > "$work/supervisor.log" 2>&1 || {
  echo "unprivileged_loop: the supervisor failed; tail of $work/supervisor.log:"; tail -20 "$work/supervisor.log"; exit 1; }
owner=$(stat -c %U "$work/run/loop.lcmlog")
echo "unprivileged_loop: log written by $owner"
if [ "$(id -u)" = 0 ] && [ "$owner" != nobody ]; then echo "unprivileged_loop: not run as nobody"; exit 1; fi
/usr/bin/python3 - "$work/run/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"unprivileged_loop: {r['tracked_frames']} / {r['frames']} tracked")
sys.exit(0 if r["frames"] >= 360 and r["tracked_frames"] >= 0.9 * r["frames"] else 1)
PY

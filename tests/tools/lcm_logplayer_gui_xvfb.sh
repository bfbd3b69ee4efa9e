#!/usr/bin/env bash
# ctest tools.lcm_logplayer_gui_xvfb: scripts/lcm-logplayer-gui starts under
# Xvfb (Debian's launcher does not on Java 17) and plays a log.
#   lcm_logplayer_gui_xvfb.sh --python PYTHON --pydir DIR --out DIR
# Writes a log of 40 heartbeat_t (the generated Python types in --pydir, 20
# ms apart), starts lcm-logger on a test-only URL and the player's window on
# the same URL, and checks that the logger recorded the 40 messages, byte for
# byte and in order. Leaves DIR/lcm_logplayer_gui.png (the window),
# DIR/played.lcmlog, DIR/player.log. Fails, never skips, when java, Xvfb,
# lcm-logger or netpbm are missing (scripts/setup installs them).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
URL="udpm://239.255.76.67:7696?ttl=0"
COUNT=40

fail() { echo "lcm_logplayer_gui_xvfb: FAIL: $*" >&2; exit 1; }

python="" pydir="" out=""
while (($#)); do
  case "$1" in
    --python) python="${2:-}"; shift ;;
    --pydir) pydir="${2:-}"; shift ;;
    --out) out="${2:-}"; shift ;;
    *) fail "unknown argument $1" ;;
  esac
  shift
done
[ -n "$out" ] || fail "--out DIR is required"
[ -f "$pydir/stickies/__init__.py" ] || fail "no generated Python types in '$pydir' (target stickies_lcmtypes_py)"
for tool in java Xvfb xwininfo xwdtopnm pnmcut pnmtopng lcm-logger "$python"; do
  command -v "$tool" >/dev/null || fail "$tool not found; run scripts/setup (packages default-jre xvfb x11-utils netpbm liblcm-bin)"
done

rm -rf "$out"
mkdir -p "$out"

pids=()
cleanup() {
  local p
  for p in ${pids[@]+"${pids[@]}"}; do kill "$p" 2>/dev/null || true; done
  for p in ${pids[@]+"${pids[@]}"}; do
    for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
    kill -9 "$p" 2>/dev/null || true
    wait "$p" 2>/dev/null || true
  done
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# The log format (docs/lcm-tools.md): 28-byte header, channel, message.
PYLOG='
import struct
def events(path):
    with open(path, "rb") as f:
        while header := f.read(28):
            sync, _, utime, chan_len, data_len = struct.unpack(">IqqII", header)
            assert sync == 0xEDA1DA01, "not an LCM log"
            yield utime, f.read(chan_len).decode(), f.read(data_len)
'
PYTHONPATH="$pydir" "$python" - "$out/source.lcmlog" "$COUNT" <<PY || fail "could not write the source log"
import struct, sys
import stickies
path, count = sys.argv[1], int(sys.argv[2])
with open(path, "wb") as f:
    for i in range(count):
        hb = stickies.heartbeat_t()
        hb.utime, hb.service, hb.pid, hb.host, hb.progress = 1700000000000000 + i * 20000, "logplayer_test", 1, "xvfb", i
        data, chan = hb.encode(), b"STICKIES_HEARTBEAT"
        f.write(struct.pack(">IqqII", 0xEDA1DA01, i, hb.utime, len(chan), len(data)) + chan + data)
PY

Xvfb -displayfd 3 -screen 0 1024x700x24 -fbdir "$out" -nolisten tcp 3>"$out/display" 2>"$out/xvfb.log" &
pids+=($!)
xvfb_pid=$!
display=""
for _ in $(seq 50); do
  display="$(tr -dc 0-9 < "$out/display")"
  [ -n "$display" ] && break
  kill -0 "$xvfb_pid" 2>/dev/null || { cat "$out/xvfb.log" >&2; fail "Xvfb exited"; }
  sleep 0.2
done
[ -n "$display" ] || fail "Xvfb did not report a display within 10 s"
export DISPLAY=":$display"
echo "lcm_logplayer_gui_xvfb: Xvfb on $DISPLAY"
source "$(dirname "$0")/xvfb_wait.sh"
wait_for_x_client "$xvfb_pid" "$out/xvfb.log"

lcm-logger --lcm-url="$URL" -f "$out/played.lcmlog" >"$out/logger.log" 2>&1 &
pids+=($!)
logger_pid=$!
sleep 1

"$repo/scripts/lcm-logplayer-gui" --lcm-url "$URL" "$out/source.lcmlog" >"$out/player.log" 2>&1 &
pids+=($!)
player_pid=$!
player_alive() {
  kill -0 "$player_pid" 2>/dev/null || { cat "$out/player.log" >&2; fail "the player JVM exited"; }
}

# The player's window, which plays the log as soon as it opens.
for i in $(seq 150); do
  player_alive
  xwininfo -root -tree 2>/dev/null | grep -q '"LogPlayer"' && break
  ((i < 150)) || { xwininfo -root -tree >&2; cat "$out/player.log" >&2; fail "no player window within 30 s"; }
  sleep 0.2
done
echo "lcm_logplayer_gui_xvfb: the 'LogPlayer' window is up"

# The log lasts 0.8 s; lcm-logger buffers its file, so stop it (it flushes
# on SIGTERM) before reading what it recorded.
sleep 4
player_alive
kill -TERM "$logger_pid"
wait "$logger_pid" 2>/dev/null || true

geometry="$(xwininfo -name LogPlayer)"
geo() { awk -v k="$1" -F: '$1 ~ k { gsub(/ /, "", $2); print $2 }' <<<"$geometry"; }
x="$(geo 'Absolute upper-left X')" y="$(geo 'Absolute upper-left Y')"
w="$(geo '^ *Width')" h="$(geo '^ *Height')"
xwdtopnm "$out/Xvfb_screen0" 2>/dev/null | pnmcut -left "$x" -top "$y" -width "$w" -height "$h" |
  pnmtopng > "$out/lcm_logplayer_gui.png" || fail "screenshot failed"
echo "lcm_logplayer_gui_xvfb: screenshot $out/lcm_logplayer_gui.png (${w}x${h})"

# The verdict: the played messages are the logged ones, in order.
PYTHONPATH="$pydir" "$python" - "$out/source.lcmlog" "$out/played.lcmlog" <<PY || fail "played messages differ"
$PYLOG
import sys
src = [d for _, c, d in events(sys.argv[1])]
got = [d for _, c, d in events(sys.argv[2]) if c == "STICKIES_HEARTBEAT"]
assert got == src, f"played {len(got)} messages, {sum(a == b for a, b in zip(got, src))} equal to the {len(src)} logged"
print(f"lcm_logplayer_gui_xvfb: {len(got)} of {len(src)} messages played, byte for byte, in order")
PY
echo "lcm_logplayer_gui_xvfb: PASS"

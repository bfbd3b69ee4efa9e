#!/usr/bin/env bash
# ctest tools.lcm_spy_xvfb: scripts/lcm-spy starts under Xvfb and decodes our
# channels.
#   lcm_spy_xvfb.sh --jar TYPES.jar --publisher stickies-spy-publisher --out DIR
# Starts Xvfb on a free display, runs scripts/lcm-spy on a test-only URL with
# a probe agent (SpyProbe.java) that dumps Spy's channel table, publishes
# heartbeat_t, frame_t, surface_t and tracking_status_t for a few seconds, and
# checks that the Spy JVM stays up, loaded every type of lcmtypes/ and shows
# each channel with its stickies type and no undecodable message. Leaves
# DIR/lcm_spy.png (the Spy window), DIR/table.tsv, DIR/spy.log. Fails, never
# skips, when java, Xvfb or netpbm are missing (scripts/setup installs them).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
URL="udpm://239.255.76.67:7698?ttl=0"
CHANNELS=(STICKIES_HEARTBEAT:heartbeat_t STICKIES_FRAME:frame_t STICKIES_SURFACE:surface_t
          STICKIES_TRACKING_STATUS:tracking_status_t)

fail() { echo "lcm_spy_xvfb: FAIL: $*" >&2; exit 1; }

jar="" publisher="" out=""
while (($#)); do
  case "$1" in
    --jar) jar="${2:-}"; shift ;;
    --publisher) publisher="${2:-}"; shift ;;
    --out) out="${2:-}"; shift ;;
    *) fail "unknown argument $1" ;;
  esac
  shift
done
[ -n "$out" ] || fail "--out DIR is required"
[ -n "$jar" ] || fail "no types jar: CMake found no javac/lcm.jar (run scripts/setup: default-jdk-headless, liblcm-java)"
[ -f "$jar" ] || fail "types jar $jar not found (target stickies_lcmtypes_jar)"
[ -x "$publisher" ] || fail "publisher $publisher not found (target stickies-spy-publisher)"
for tool in java javac jar Xvfb xwininfo xwdtopnm pnmcut pnmtopng; do
  command -v "$tool" >/dev/null || fail "$tool not found; run scripts/setup (packages default-jre default-jdk-headless xvfb x11-utils netpbm)"
done

rm -rf "$out"
mkdir -p "$out/probe"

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

# The probe agent: reads Spy's channel table from inside its JVM.
javac -nowarn -d "$out/probe" "$here/SpyProbe.java" || fail "javac SpyProbe.java failed"
printf 'Premain-Class: SpyProbe\n' > "$out/probe.mf"
jar cfm "$out/spy_probe.jar" "$out/probe.mf" -C "$out/probe" . || fail "jar of the probe failed"

# Xvfb on the first free display; -fbdir keeps the screen as an XWD file.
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
echo "lcm_spy_xvfb: Xvfb on $DISPLAY"
source "$(dirname "$0")/xvfb_wait.sh"
wait_for_x_client "$xvfb_pid" "$out/xvfb.log"

JAVA_TOOL_OPTIONS="-javaagent:$out/spy_probe.jar=$out/table.tsv" \
  "$repo/scripts/lcm-spy" --jar "$jar" --lcm-url "$URL" >"$out/spy.log" 2>&1 &
pids+=($!)
spy_pid=$!

spy_alive() {
  kill -0 "$spy_pid" 2>/dev/null || { cat "$out/spy.log" >&2; fail "the Spy JVM exited"; }
}
for i in $(seq 150); do
  spy_alive
  xwininfo -root -tree 2>/dev/null | grep -q '"LCM Spy"' && break
  ((i < 150)) || { cat "$out/spy.log" >&2; fail "no 'LCM Spy' window within 30 s"; }
  sleep 0.2
done
echo "lcm_spy_xvfb: the 'LCM Spy' window is up"

"$publisher" "$URL" 7 20 &
pids+=($!)
pub_pid=$!
sleep 5
spy_alive

# Screenshot of the Spy window while the messages flow.
geometry="$(xwininfo -name "LCM Spy")"
geo() { awk -v k="$1" -F: '$1 ~ k { gsub(/ /, "", $2); print $2 }' <<<"$geometry"; }
x="$(geo 'Absolute upper-left X')" y="$(geo 'Absolute upper-left Y')"
w="$(geo '^ *Width')" h="$(geo '^ *Height')"
xwdtopnm "$out/Xvfb_screen0" 2>/dev/null | pnmcut -left "$x" -top "$y" -width "$w" -height "$h" |
  pnmtopng > "$out/lcm_spy.png" || fail "screenshot failed"
[ -s "$out/lcm_spy.png" ] || fail "empty screenshot"
echo "lcm_spy_xvfb: screenshot $out/lcm_spy.png (${w}x${h})"

wait "$pub_pid" || fail "the publisher failed"
sleep 1
spy_alive

# The verdict: all our types loaded, each channel decoded as its type.
ntypes="$(ls "$repo"/lcmtypes/*.lcm | wc -l)"
found="$(sed -n 's/^Found \([0-9]*\) LCM types.*/\1/p' "$out/spy.log" | head -1)"
[ -n "$found" ] || { cat "$out/spy.log" >&2; fail "Spy did not report its LCM types"; }
((found >= ntypes)) || fail "Spy found $found LCM types, lcmtypes/ has $ntypes (stale jar?)"
[ -s "$out/table.tsv" ] || fail "the probe wrote no channel table"
cat "$out/table.tsv"
! grep -qiE 'ClassNotFound|NoClassDefFound|Exception' "$out/spy.log" ||
  { cat "$out/spy.log" >&2; fail "Spy logged an exception"; }
header="$(grep -m1 '^# Channel' "$out/table.tsv" | sed 's/^# //')" || fail "no table header in the probe output"
col() { awk -F'\t' -v name="$1" '{ for (i = 1; i <= NF; ++i) if ($i == name) { print i; exit } }' <<<"$header"; }
ctype="$(col Type)" cnum="$(col 'Num Msgs')" cundec="$(col Undecodable)"
[ -n "$ctype" ] && [ -n "$cnum" ] || fail "unexpected Spy table header: $header"
for entry in "${CHANNELS[@]}"; do
  channel="${entry%%:*}" type="${entry#*:}"
  row="$(awk -F'\t' -v c="$channel" '$1 == c' "$out/table.tsv")"
  [ -n "$row" ] || fail "Spy shows no channel $channel"
  got_type="$(cut -f"$ctype" <<<"$row")" num="$(cut -f"$cnum" <<<"$row")"
  [ "$got_type" = "$type" ] || fail "$channel decoded as '$got_type', expected $type"
  ((num > 0)) || fail "$channel: no message counted"
  if [ -n "$cundec" ]; then
    undec="$(cut -f"$cundec" <<<"$row")"
    [ "$undec" = 0 ] || fail "$channel: $undec undecodable messages"
  fi
  echo "lcm_spy_xvfb: $channel -> $got_type ($num messages)"
done
echo "lcm_spy_xvfb: PASS"

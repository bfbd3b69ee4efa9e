#!/usr/bin/env bash
# tools.lcm_logger_complete: lcm-logger through scripts/lcm-logger (the
# deeper LCM receive queue, services/lcm_queue) records every message of a
# burst that LCM's default 30-message subscription queue cannot hold.
#   lcm_logger_complete.sh BURST_TOOL LIB_DIR OUT_DIR PORT
# The burst is published as fast as one process can (20000 x 200 bytes, a
# few ms of CPU between the logger's dispatches is enough to overflow 30).
# The run without the module is printed for comparison, not asserted: how
# much it loses depends on scheduling.
set -euo pipefail
burst=$1 libdir=$2 out=$3 port=$4
here=$(cd "$(dirname "$0")/../.." && pwd)
n=20000
url="udpm://239.255.76.67:${port}?ttl=0&recv_buf_size=33554432"
mkdir -p "$out"
run() {  # label, logger command...
  local label=$1
  shift
  local log="$out/$label.lcmlog"
  rm -f "$log"
  "$@" --lcm-url="$url" -q "$log" &
  local pid=$!
  sleep 0.5
  "$burst" publish "$url" BURST "$n" 0 200
  sleep 1
  kill -INT "$pid"
  wait "$pid" || true
  echo "$label: $("$burst" count "$log" BURST "$n" || true)"
  "$burst" count "$log" BURST "$n" >/dev/null
}
run lcm_default lcm-logger || true
STICKIES_LCM_QUEUE_MODULE="$libdir/libstickies-lcm-queue.so" run with_module "$here/scripts/lcm-logger"
echo "tools.lcm_logger_complete: every message of the burst logged"

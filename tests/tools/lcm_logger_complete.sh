#!/usr/bin/env bash
# tools.lcm_logger_complete: lcm-logger through scripts/lcm-logger (the
# deeper LCM receive queue, services/lcm_queue) records every message of a
# burst that LCM's default 30-message subscription queue cannot hold.
#   lcm_logger_complete.sh BURST_TOOL LIB_DIR OUT_DIR PORT
# The burst is published as fast as one process can (10000 x 200 bytes: a
# few ms between the logger's dispatches overflow 30; the 32 MB socket
# buffer holds the whole burst should LCM's receive thread get no CPU).
# The logger is known to be listening before the burst (a READY message
# reaches its log), however slowly it starts on a loaded machine.
# The run without the module is printed for comparison, not asserted: how
# much it loses depends on scheduling.
set -euo pipefail
burst=$1 libdir=$2 out=$3 port=$4
here=$(cd "$(dirname "$0")/../.." && pwd)
n=10000
url="udpm://239.255.76.67:${port}?ttl=0&recv_buf_size=33554432"
mkdir -p "$out"
run() {  # label, logger command...
  local label=$1
  shift
  local log="$out/$label.lcmlog"
  rm -f "$log"
  "$@" --lcm-url="$url" -q --flush-interval=50 "$log" &
  local pid=$!
  local ready=0
  for _ in $(seq 1 100); do
    "$burst" publish "$url" READY 1 0 8
    sleep 0.1
    if [ -s "$log" ] && "$burst" count "$log" READY 1 >/dev/null; then ready=1; break; fi
  done
  if [ "$ready" != 1 ]; then echo "$label: the logger never recorded READY in 10 s"; kill -9 "$pid"; return 1; fi
  local drops0 drops1
  drops0=$(nstat -az UdpRcvbufErrors 2>/dev/null | awk '/UdpRcvbufErrors/{print $2}')
  "$burst" publish "$url" BURST "$n" 0 200
  sleep 1
  kill -INT "$pid"
  wait "$pid" || true
  drops1=$(nstat -az UdpRcvbufErrors 2>/dev/null | awk '/UdpRcvbufErrors/{print $2}')
  echo "$label: $("$burst" count "$log" BURST "$n" || true) (kernel UdpRcvbufErrors +$(( ${drops1:-0} - ${drops0:-0} )))"
  "$burst" count "$log" BURST "$n" >/dev/null
}
run lcm_default lcm-logger || true
STICKIES_LCM_QUEUE_MODULE="$libdir/libstickies-lcm-queue.so" run with_module "$here/scripts/lcm-logger"
echo "tools.lcm_logger_complete: every message of the burst logged"

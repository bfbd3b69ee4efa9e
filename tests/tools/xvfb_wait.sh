# Sourced by the Xvfb tools tests (lcm_spy_xvfb.sh, lcm_logplayer_gui_xvfb.sh).
# wait_for_x_client XVFB_PID LOG: returns once $DISPLAY takes a client
# (xwininfo -root); calls the caller's `fail` when the server exits or takes
# none within 5 s. Once (CI rehearsal, 2026-12-21) a JVM could not connect
# to the display Xvfb had just reported, so the JVM starts only after this.
wait_for_x_client() {
  local pid="$1" log="$2"
  for _ in $(seq 50); do
    xwininfo -root >/dev/null 2>&1 && return 0
    kill -0 "$pid" 2>/dev/null || { cat "$log" >&2; fail "Xvfb exited after reporting $DISPLAY"; }
    sleep 0.1
  done
  ls -la /tmp/.X11-unix >&2 || true
  cat "$log" >&2 || true
  fail "Xvfb on $DISPLAY takes no client within 5 s"
}

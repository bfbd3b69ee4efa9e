#!/usr/bin/env bash
# ctest ecosystem.run_out_logs: a short lock-step run with run.out=DIR keeps
# every process's own log in DIR/logs/NAME.log (the supervisor's and each
# service's, named as in the config's services), and run.logger_split_mb /
# run.logger_rotate reach lcm-logger: the control log is split into the
# rotated files loop.lcmlog.0 (newest) and loop.lcmlog.1, no more.
#   run_out_logs.sh BIN_DIR SIM_YAML OUT_DIR INSTANCE
set -euo pipefail
bin=$1 config=$2 out=$3 instance=$4
rm -rf "$out"
"$bin/stickies-supervisor" --config "$config" --set "run.out=$out" --set run.duration_s=0.5 \
  --set run.instance="$instance" --set run.logger_split_mb=0.01 --set run.logger_rotate=2 \
  --set supervisor.startup_grace_s=30 --set supervisor.liveness_timeout_s=10 --no-analyze
bad=0
for name in supervisor rig_sim capture surface_tracker fiducial_tracker controller projector; do
  f="$out/logs/$name.log"
  if [ ! -s "$f" ]; then echo "FAIL: no $f"; bad=1; continue; fi
  if ! grep -q "\[$name\]" "$f"; then echo "FAIL: $f has no line of [$name]:"; head -3 "$f"; bad=1; fi
done
for f in loop.lcmlog.0 loop.lcmlog.1; do
  [ -s "$out/$f" ] || { echo "FAIL: no $out/$f (run.logger_split_mb 0.01, run.logger_rotate 2)"; bad=1; }
done
[ ! -e "$out/loop.lcmlog.2" ] || { echo "FAIL: $out/loop.lcmlog.2 kept with run.logger_rotate 2"; bad=1; }
[ ! -e "$out/loop.lcmlog" ] || { echo "FAIL: $out/loop.lcmlog written as well as the split files"; bad=1; }
ls -l "$out" "$out/logs"
exit $bad

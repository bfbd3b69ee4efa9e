# Every channel on the control URL again, on top of configs/sim.yaml (which
# puts the per-frame channels on udpm groups of their own, docs/realtime.md
# "Channel groups"):
#   build/bin/stickies-supervisor --config configs/sim.yaml --config configs/one_url.yaml
# For a plain lcm-logger or lcm-spy on udpm://239.255.76.67:7667 that should
# see the whole loop. The price, measured 2026-12-22 11:08-11:10 UTC (quiet,
# as root, SCHED_FIFO; README "Real time after these changes"): every
# process on the URL receives every datagram (56.6 per frame for the six
# services instead of 11.2), capture-to-command p50 0.70-0.79 ms instead of
# 0.65-0.73, the pipeline's CPU at 400 fps 54 % instead of 43 %, at 750 fps
# 83-98 % instead of 70-75 %; at 1000 fps the supervisor (normal scheduling)
# fell behind the control URL and killed rig_sim as hung.
lcm:
  groups: []

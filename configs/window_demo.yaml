# The simulated loop with the projector's picture on a display as well
# (docs/window-projector.md): a layer over configs/sim.yaml, which it changes
# only where written here. The projector service uses the window backend,
# which also drives stickies-rig-sim (projector.window.drive_sim), so the
# loop runs exactly as in configs/sim.yaml while a window shows what the
# projector shows. Real-time clock, 20 s, so that a person can watch:
#   build/bin/stickies-supervisor --config configs/sim.yaml --config configs/window_demo.yaml \
#       --set run.out=out/window_demo
# Fullscreen on a second monitor (a projector plugged in as a display):
#   ... --set projector.window.fullscreen=true --set projector.window.monitor=1
# At 60 Hz an ordinary display cannot hide the fiducial frames: F / ~F
# flicker visibly. show: average gives the picture a person would see from a
# real 2400 Hz DMD instead.

run:
  duration_s: 20         # seconds (real time: wall-clock seconds)

projector:
  backend: window
  window:
    drive_sim: true      # the commands go to rig_sim too: the simulated loop runs unchanged
    display: ""          # "" = $DISPLAY
    fullscreen: false    # true: fullscreen on `monitor` (no window manager needed)
    monitor: ""          # RandR monitor index ("1") or name ("HDMI-1"); "" = the primary
    geometry: [0, 0, 1024, 768]   # windowed: x, y, width, height
    fps: 60              # the display's refresh rate
    show: sequence       # sequence: content, every 6th refresh F / ~F (visible flicker); average: a DMD's look
    fiducial_every: 6

controller:
  # sim.yaml leaves it to the clock (1.0 in realtime); the demo keeps the lock-step value.
  horizon_frames: 2.0    # predictive: frames from a measurement to the frame its command is seen

rig:
  clock: realtime        # a person watches: wall clock (lockstep runs as fast as the processes)

# The simulated loop with the projector's picture on a display as well
# (docs/window-projector.md). The projector service uses the window backend,
# which also drives stickies-rig-sim (projector.window.drive_sim), so the
# loop runs exactly as in configs/sim.yaml while a window shows what the
# projector shows. Real-time clock, 20 s, so that a person can watch:
#   build/bin/stickies-supervisor --config configs/window_demo.yaml --set run.out=out/window_demo
# Fullscreen on a second monitor (a projector plugged in as a display):
#   ... --set projector.window.fullscreen=true --set projector.window.monitor=1
# At 60 Hz an ordinary display cannot hide the fiducial frames: F / ~F
# flicker visibly. show: average gives the picture a person would see from a
# real 2400 Hz DMD instead. The rest of the keys are those of configs/sim.yaml.

lcm:
  # ttl=0: nothing leaves this machine. For several hosts see
  # configs/two_hosts.yaml (and README: LCM has no authentication).
  url: udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304
  # Bulk traffic (observer view, recorded frames) on its own port, so the
  # control subscribers never receive it.
  bulk_url: udpm://239.255.76.67:7668?ttl=0&recv_buf_size=16777216
  # channels: {frame: STICKIES_FRAME, ...}   # names, see common/util/channels.h

run:
  duration_s: 20         # seconds (real time: wall-clock seconds)
  seed: 1                # noise and random motion: same seed, same run
  out: ""                # a directory: log + report + pictures there (scripts/demo sets it)

transport:
  mode: shm              # shm: frames in a shared-memory ring; inline: pixels in STICKIES_FRAME
  ring: /stickies_frames
  slots: 16

capture:
  backend: sim
  record:
    enabled: false       # also publish the pixels on the bulk URL (STICKIES_FRAME_RECORD)
    every: 1             # every n-th frame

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
  width_px: 1024
  height_px: 768
  # The user's rectangle (projector px, [x, y, width, height]): the init
  # frames (WHITE, BLACK, ARUCO, ARUCO_INV) are shown there; it must land on
  # the textured sheet.
  init_rect_px: [351.5, 223.5, 320, 320]
  hide_after_ms: 10      # realtime only: hide the content (keep the fiducial) when commands stop
  watchdog_ms: 100       # realtime only: blank everything when commands stop
  content:
    image: ""            # the sticky's content; "" = a generated test card
    width: 512
    height: 512

controller:
  type: predictive       # paper: the paper's Smith predictor + PD; predictive: ours (docs/control.md)
  k: 1                   # paper: dead time of the Smith predictor, frames
  kp: 0.15               # paper: proportional gain
  kd: 4.0                # paper: derivative gain
  horizon_frames: 2.0    # predictive: frames from a measurement to the frame its command is seen

surface_tracker:
  roi_margin_px: 24      # pixels around the quads that are converted for ESM
  # wait_fiducial_ms: 1000 in lockstep, 2 in realtime

fiducial_tracker:
  roi_margin_px: 24

rig:
  clock: realtime        # a person watches: wall clock (lockstep runs as fast as the processes)
  camera_fps: 400        # one camera frame per fiducial slot
  binary_per_camera: 6   # binary frames per camera frame: 2400 Hz, fiducial every 6th
  latency_frames: 1.5    # command latency in camera frames (paper: between 1 and 2)
  lockstep_timeout_ms: 1000
  observer_every: 13     # observer-view frames: every 13th camera frame (~30 fps)
  # hold_s: the sheet holds still this long before moving, s (initialisation;
  # default 0.1 in lockstep, 0.5 in realtime)
  # Shorthands: motion: circular | shake | spin | random | static (or a
  # motion map), trajectory: a CSV path, texture: an image path,
  # camera_motion: like motion.
  motion: circular
  # The rig model (camera, projector, plane, render): configs/rig.yaml
  # documents every key; all default to the values there.
  plane:
    texture: /usr/share/doc/opencv-doc/examples/data/graf1.png

tracking: {}             # tracker settings: configs/tracking.yaml documents every key

supervisor:              # restarts (docs/loop.md, "Supervision")
  strategy: rest_for_one # a failed service and every later one restart; one_for_one: only it
  max_restarts: 5        # failures allowed in period_s; one more: SAFE (projector blanked, all stopped, exit 3)
  period_s: 10
  backoff_initial_s: 0.05  # n-th failure in the window waits initial x 2^(n-1), capped, jitter 0.8-1.2
  backoff_max_s: 2

# started in this order by stickies-supervisor; per service also (defaults):
# restart: permanent | transient | temporary, startup_grace_s: 3,
# liveness_timeout_s: 1.0 (0 = off), shutdown_timeout_s: 2, cpu_affinity: [cores]
services:
  - {name: rig_sim, argv: ["${bin}/stickies-rig-sim"], main: true}
  - {name: capture, argv: ["${bin}/stickies-capture"]}
  - {name: surface_tracker, argv: ["${bin}/stickies-surface-tracker"]}
  - {name: fiducial_tracker, argv: ["${bin}/stickies-fiducial-tracker"]}
  - {name: controller, argv: ["${bin}/stickies-controller"]}
  - {name: projector, argv: ["${bin}/stickies-projector"]}

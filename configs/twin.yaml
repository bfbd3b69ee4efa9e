# The twin: every pipeline service on its hardware backend, the devices
# emulated at their wire interfaces (docs/twin.md).
#   camera    capture.backend aravis (GigE Vision through Aravis), served by
#             stickies-aravis-sim-bridge: rig_sim's frames as an Aravis fake
#             GigE camera, one frame per rig exposure (the trigger), frame
#             ids counting them from 1, device time = the exposure time;
#   projector projector.backend usb (libusb), talking to stickies-dmd-board:
#             a DMD board played by umockdev (usbdevfs, protocol version 3),
#             the projector's launcher. The board hands every command it
#             receives to rig_sim, and reports over USB what rig_sim says it
#             showed: rig_sim learns what is projected only through it.
# What each exposure showed comes only from the board's reports
# (pattern_source projector_state, slot from the camera's frame counter):
# no pipeline service reads simulator metadata, every STICKIES_FRAME has
# sim_time_us = -1 (test: ctest -L twin).
#   build/bin/stickies-supervisor --config configs/twin.yaml --set run.out=out/twin
lcm:
  # ttl=0: nothing leaves this machine. For several hosts see
  # configs/two_hosts.yaml (and README: LCM has no authentication).
  url: udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304
  # Bulk traffic (observer view, recorded frames) on its own port, so the
  # control subscribers never receive it.
  bulk_url: udpm://239.255.76.67:7668?ttl=0&recv_buf_size=16777216
  # channels: {frame: STICKIES_FRAME, ...}   # names, see common/util/channels.h

run:
  duration_s: 5          # simulated seconds (rig_sim renders duration x camera_fps frames)
  seed: 1                # noise and random motion: same seed, same run
  out: ""                # a directory: log + report + pictures there (scripts/demo sets it)

transport:
  mode: shm              # shm: frames in a shared-memory ring; inline: pixels in STICKIES_FRAME
  ring: /stickies_frames
  slots: 16

capture:
  backend: aravis
  aravis:
    device: 127.0.0.1    # the bridge's fake camera, opened by address (no discovery broadcast)
    trigger: software    # the bridge fires the trigger at each rig frame (software_trigger_hz: 0)
    # What each exposure showed: the board's reports only. The camera counts
    # the board's triggers (the bridge's, one per rig exposure): frame id 1
    # = slot 0. Lock-step: the rig waits for the loop, so a report late by a
    # loaded CPU is worth waiting for (capture heartbeats meanwhile).
    pattern_source: projector_state
    # An exposure the board has not reported yet goes out at once when the
    # projector's commands make its state certain by the lock-step rules (a
    # loop command of frame s is shown from slot s + effect_slots =
    # ceil(rig.latency_frames)); else it waits for the report. A report that
    # contradicts a published prediction is counted, and the frames wait for
    # reports for fallback_slots (docs/camera.md, "Predicted shown states").
    projector_state:
      slot_from: counter
      report_wait_ms: 200
      predict: {rule: lockstep, effect_slots: 2, horizon_slots: 4, fallback_slots: 400}
    exposure_us: 400
    gain: 1              # the fake's GainRaw; the pixels come from the rig anyway
    frame_timeout_ms: 2000  # lock-step: the rig may wait for commands that long
    gige:
      packet_size: 8192  # loopback MTU is 64 KiB: fewer packets per frame
      # lock-step, on a loaded test machine: the stream thread can be off
      # the CPU for >100 ms; give a late frame 2 s rather than drop it
      # (the fake answers no packet resend, so only waiting helps)
      frame_retention_us: 2000000
  record:
    enabled: false       # also publish the pixels on the bulk URL (STICKIES_FRAME_RECORD)
    every: 1             # every n-th frame

projector:
  backend: usb           # the DMD board over libusb (docs/projector-protocol.md), here stickies-dmd-board
  state_per_report: true # STICKIES_PROJECTOR_STATE after every board status too: capture waits for them
  usb: {serial: STK-TWIN-0001}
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
  clock: lockstep        # lockstep (deterministic) | realtime (wall clock)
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
  # the bridge heartbeats once capture acquires: no frame is rendered before the camera path is up
  wait_for: [aravis_bridge, capture, surface_tracker, fiducial_tracker, controller, projector]
  # The rig model (camera, projector, plane, render): configs/rig.yaml
  # documents every key; all default to the values there.
  plane:
    texture: /usr/share/doc/opencv-doc/examples/data/graf1.png

aravis_bridge:
  interface: 127.0.0.1
  serial: STKSIM0

tracking: {}             # tracker settings: configs/tracking.yaml documents every key

supervisor:              # restarts (docs/loop.md, "Supervision")
  standby: false         # no warm spares: capture and projector open devices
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
  - {name: aravis_bridge, argv: ["${bin}/stickies-aravis-sim-bridge"]}
  - {name: capture, argv: ["${bin}/stickies-capture"]}
  - {name: surface_tracker, argv: ["${bin}/stickies-surface-tracker"]}
  - {name: fiducial_tracker, argv: ["${bin}/stickies-fiducial-tracker"]}
  - {name: controller, argv: ["${bin}/stickies-controller"]}
  # The board comes up first in a umockdev testbed of its own, then execs
  # the projector in it (same pid); it stops with the projector.
  - {name: projector, argv: ["/usr/bin/umockdev-wrapper", "${bin}/stickies-dmd-board", "${bin}/stickies-projector"]}

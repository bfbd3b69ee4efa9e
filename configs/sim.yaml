# The closed loop on the virtual rig: every process, its settings and the
# LCM contract. Run it with
#   build/bin/stickies-supervisor --config configs/sim.yaml --set run.out=out/try
# Any key can be overridden with --set key.sub=value (passed to every
# service). Every key is optional unless marked; bad values are errors that
# name this file and the key. Units: px, ms, s, Hz as named.

lcm:
  # ttl=0: nothing leaves this machine. For several hosts see
  # configs/two_hosts.yaml (and README: LCM has no authentication).
  url: udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304
  # Bulk traffic (observer view, recorded frames) on its own port, so the
  # control subscribers never receive it.
  bulk_url: udpm://239.255.76.67:7668?ttl=0&recv_buf_size=16777216
  # channels: {frame: STICKIES_FRAME, ...}   # names, see common/util/channels.h
  # The hot channels on udpm groups of their own (the control URL with its
  # port moved by port_offset): LCM hands every datagram on a URL to every
  # process on it, so a channel on its own group wakes only its subscribers.
  # The loggers record each group (DIR/loop.gK.lcmlog) and merge them into
  # loop.lcmlog at the end; lcm-spy: one per group URL (docs/realtime.md).
  groups:
    - {port_offset: 12000, channels: [STICKIES_SIM_CAMERA]}
    - {port_offset: 13000, channels: [STICKIES_FRAME]}
    - {port_offset: 14000, channels: [STICKIES_SURFACE]}
    - {port_offset: 15000, channels: [STICKIES_FIDUCIAL]}
    - {port_offset: 16000, channels: [STICKIES_PROJECTOR_CMD]}
    - {port_offset: 17000, channels: [STICKIES_SIM_PROJECTOR]}
    - {port_offset: 18000, channels: [STICKIES_SIM_PROJECTOR_STATUS]}
    - {port_offset: 19000, channels: [STICKIES_PROJECTOR_STATE]}
    - {port_offset: 20000, channels: [STICKIES_TRUTH]}

run:
  # Several runs on one machine: instance N moves both LCM ports by 2N and
  # suffixes both shm rings with _iN (0: the values here); keys given with
  # --set keep their value (common/util/run_instance.h).
  instance: 0
  duration_s: 5          # simulated seconds (rig_sim renders duration x camera_fps frames)
  seed: 1                # noise and random motion: same seed, same run
  out: ""                # a directory: log + report + pictures there (scripts/demo sets it)

transport:
  mode: shm              # shm: frames in a shared-memory ring; inline: pixels in STICKIES_FRAME
  ring: /stickies_frames
  slots: 16
  # inline only, real time: a tracker behind on the bulk URL handles the
  # frames exposed up to newest_frame_keep_ms before the newest, in order,
  # and answers older ones as superseded (newest_frame_only: true by default
  # in real time; docs/multihost.md "Newest frame first")
  # newest_frame_keep_ms: 20

capture:
  backend: sim
  record:
    enabled: false       # also publish the pixels on the bulk URL (STICKIES_FRAME_RECORD)
    every: 1             # every n-th frame

projector:
  backend: sim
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
    # source: image      # image | video | animation | audio_spectrum (video:, audio: name the file)
    # sequence: grey     # grey (the observer in grey, as before) | paper4 | bitplanes24 | [R7, G7, ..., F, ...]
    # content_level / fiducial_level: 1.0, annotations: {anchors: [{label, texel: [x, y], colour}]}
    # every key: docs/content.md; the applications' overlays: configs/apps/

controller:
  type: predictive       # paper: the paper's Smith predictor + PD; predictive: ours (docs/control.md)
  k: 1                   # paper: dead time of the Smith predictor, frames
  kp: 0.15               # paper: proportional gain
  kd: 4.0                # paper: derivative gain
  # horizon_frames: frames from a measurement to the frame its command is seen (predictive); default 2.0
  #   (rig.latency_frames 1.5 + half a frame). Real time learns it (learn_horizon: true unless this or
  #   horizon_frames is set): from when each command is drawn and how late it is made (docs/control.md)
  # Content only while tracking is trusted (docs/supervision.md, "Nothing misaligned shown"):
  # hide_content: true   # false: content stays up while lost (the old behaviour)
  # (camera px, max over the corners)
  # hide_drift_px: 2.0   # untracked frames: hide once the sheet's speed x frames held exceeds this
  # show_within_px: 1.5  # hidden content returns when the fiducial is seen this close to the sheet
  # hide_misaligned_px: 4.0  # a tracked frame whose fiducial is seen this far off the sheet hides it (a jump)
  # seq_restart_frames: 100  # a frame this many frames before the newest used is a restarted camera count, not late

surface_tracker:
  roi_margin_px: 24      # pixels around the quads that are converted for ESM
  # wait_fiducial_ms: 1000 in lockstep, 2 in realtime
  # reacquire_fresh_ms: 0 in lockstep, 8 in realtime (an older re-acquired pose is searched again in the next WHITE frame)
  # reacquire_near_levels: 4  # pyramid levels of the re-acquisition near the predicted pose (0: whole-frame search only)
  # opencv_threads: 1    # OpenCV worker threads for the initialiser (1: measured 10-20 ms per re-init, vs 70-100 ms with the pool)

fiducial_tracker:
  roi_margin_px: 24

rig:
  clock: lockstep        # lockstep (deterministic) | realtime (wall clock)
  camera_fps: 400        # one camera frame per fiducial slot
  binary_per_camera: 6   # binary frames per camera frame: 2400 Hz, fiducial every 6th
  latency_frames: 1.5    # projector delay from the exposure a command answers, camera frames, both clocks (paper: 1-2)
  lockstep_timeout_ms: 1000
  # outage: {service: controller, at_frame: 400, frames: 12}  # lock-step: that service away for 12 frames
  #   while the sheet moves, then killed and taken over (docs/loop.md, "A service's outage on the simulated clock")
  observer_every: 13     # observer-view frames: every 13th camera frame (~30 fps)
  # observer_gain: 1.6   # the observer's exposure; observer_ambient_dn: its room light (< 0: the camera's 60)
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
  strategy: one_for_one  # only the failed service restarts (or its spare is promoted); rest_for_one: it and every later one
  max_restarts: 5        # failures allowed in period_s; one more: SAFE (projector blanked, all stopped, exit 3)
  period_s: 10
  backoff_initial_s: 0.05  # n-th failure in the window waits initial x 2^(n-1), capped, jitter 0.8-1.2
  backoff_max_s: 2
  resume: true           # a restarted service gets the templates and the last poses again (no re-init needed)
  hang_inputs: 8         # a pipeline stage owing this many answers to its input ...
  hang_after_ms: 30      # ... the oldest this old, and stopped or asleep on no CPU: hung (0 = off; docs/supervision.md)
  standby: true          # a warm spare of each pipeline service on the sim backends, promoted on a failure (docs/supervision.md); or a list of names
  reinit:                # re-initialisation after loss (docs/supervision.md); one supervisor owns it
    # owner: hostA       # the --host that runs it; unset: the supervisor started without --host
    lost_after_frames: 8     # untracked frames while tracking -> LOST (the loss detector can say so sooner)
    stall_frames: 40         # frames of any kind without a tracked one -> LOST (e.g. a blanked projector)
    attempt_timeout_s: 0.1   # loop time per attempt (> the init round trip: 0.03 livelocked in real time); then a new request id, at the other rectangle
    fail_after_s: 5          # LOST this long -> FAILED -> SAFE; 0 = keep trying
    startup_fail_after_s: 0  # the same for the start-up initialisation; 0 = wait for the user

realtime:                # scheduling of every service (docs/realtime.md, "Scheduling")
  priority: 10           # SCHED_FIFO 1-99 for the service and its threads, in real time only
                         # (lockstep: true for lock-step too); refused without root or
                         # RLIMIT_RTPRIO (a warning, normal scheduling); 0 = off
  # services: [...]      # only these; mlockall: true also locks their memory

heartbeat:
  period_s: 0.5          # every service's STICKIES_HEARTBEAT; keep liveness_timeout_s a few periods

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

# A real rig: Basler acA640-750um camera (USB3 Vision, 640x480 Mono8, up to
# ~750 fps) on a hardware trigger from the USB DMD controller board, which
# also reports its binary frame counter and F/~F phase. No rig_sim: the
# world is real, so there is no ground truth and no main service; the
# supervisor runs until SIGINT / SIGTERM:
#   build/bin/stickies-supervisor --config configs/hardware/basler_acA640-750um.yaml
# Record a session: --set run.out=out/rig --set capture.record.enabled=true.
# Before the first run: docs/camera.md (udev rule, usbfs memory, checking
# the camera) and docs/projector-protocol.md (the board).

# No rig section and a real camera: every process runs in real time
# (common/util/loop_mode.h).
lcm:
  url: udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304
  bulk_url: udpm://239.255.76.67:7668?ttl=0&recv_buf_size=16777216

run:
  out: ""

transport:
  mode: shm
  ring: /stickies_frames
  slots: 16

capture:
  backend: aravis          # docs/camera.md documents every key below
  record:
    enabled: false
    every: 1
  aravis:
    device: ""             # "" = the first camera found; better the serial, e.g. "22012345"
    width: 640
    height: 480
    offset_x: 0
    offset_y: 0
    binning: 1
    exposure_us: 400       # the paper's operating point
    gain: 16               # the paper's value; on the ace USB3 Gain is in dB (0-24): check the picture
    trigger: hardware      # FrameStart, TriggerMode On, rising edge
    trigger_source: Line1  # the opto-coupled input, wired to the board's camera trigger (every 6th binary frame)
    buffers: 32
    stream_priority: realtime   # Aravis' stream thread SCHED_FIFO (root, CAP_SYS_NICE or rtkit)
    frame_timeout_ms: 1000 # no trigger this long: logged, the camera probed
    reconnect: {initial_s: 0.2, max_s: 5}
    # F/~F per frame from the board's phase output wired to GPIO Line3,
    # latched by the camera in each frame's chunk data (exact per frame);
    # mode (TRACK/INIT/BLANK) and corners from STICKIES_PROJECTOR_STATE.
    # Without that wire: pattern_source: projector_state (docs/camera.md).
    pattern_source: line_status
    line_status: {chunk: ChunkLineStatusAll, bit: 2}   # bit 2 = Line3
    projector_state: {binary_per_camera: 6, binary_fps: 2400}
    features:              # Basler ace USB3 names, applied in this order
      LineSelector: Line3
      LineMode: Input
      ChunkModeActive: "true"
      ChunkSelector: LineStatusAll
      ChunkEnable: "true"
      DeviceLinkThroughputLimitMode: "Off"   # full USB3 bandwidth: 640x480 at 750 fps is 230 MB/s

projector:
  backend: usb             # the DMD board over libusb (docs/projector-protocol.md)
  width_px: 1024           # the DMD's mirror array
  height_px: 768
  init_rect_px: [351.5, 223.5, 320, 320]   # where the init frames go: on the sheet
  hide_after_ms: 10        # realtime: hide the content (keep the fiducial) when commands stop
  watchdog_ms: 100         # realtime: blank everything when commands stop
  usb:
    # pid.codes test PID (in-house testing only): a board with its own PID
    # changes this and configs/udev/71-stickies-dmd.rules together.
    vid: 0x1209
    pid: 0x0001
    serial: ""             # the board's iSerialNumber; "" = the first 1209:0001 found
    interface: 0           # vendor-specific interface with the two bulk endpoints
    endpoint_out: 0x01     # commands, 136 bytes each
    endpoint_in: 0x81      # status, 48 bytes each
    command_timeout_ms: 100
    status_timeout_ms: 1000
    control_timeout_ms: 200
    reconnect_initial_ms: 100
    reconnect_max_ms: 2000
    transfers_in_flight: 4
    queue_depth: 32

controller:
  type: predictive
  horizon_frames: 2.0

surface_tracker:
  roi_margin_px: 24

fiducial_tracker:
  roi_margin_px: 24

tracking: {}             # configs/tracking.yaml documents every key

supervisor:
  strategy: rest_for_one
  max_restarts: 5
  period_s: 10
  backoff_initial_s: 0.05
  backoff_max_s: 2

# No main service: runs until stopped. capture and projector first, so that
# a restart of either restarts the trackers and the controller after it.
services:
  - {name: capture, argv: ["${bin}/stickies-capture"]}
  - {name: surface_tracker, argv: ["${bin}/stickies-surface-tracker"]}
  - {name: fiducial_tracker, argv: ["${bin}/stickies-fiducial-tracker"]}
  - {name: controller, argv: ["${bin}/stickies-controller"]}
  - {name: projector, argv: ["${bin}/stickies-projector"]}

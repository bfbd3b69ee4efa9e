# A real rig: Basler acA640-750um camera + the USB DMD controller board.
# (This file was started with only the projector section; the camera's
# sections are merged in beside it.)

projector:
  backend: usb             # the DMD board over libusb (docs/projector-protocol.md)
  width_px: 1024           # the DMD's mirror array
  height_px: 768
  init_rect_px: [351.5, 223.5, 320, 320]   # where the init frames go: on the sheet
  watchdog_ms: 100         # realtime: blank the content when commands stop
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

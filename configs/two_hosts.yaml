# The loop on two machines (an example: adapt the names). Host "rig" drives
# the camera and projector (here the virtual rig) and the controller; host
# "vision" runs the two trackers. Start one supervisor per host with the same
# file:
#   rig:     build/bin/stickies-supervisor --config configs/two_hosts.yaml --host rig
#   vision:  build/bin/stickies-supervisor --config configs/two_hosts.yaml --host vision
# Frames cross the network inside STICKIES_FRAME (transport: inline) on the
# bulk URL, so no shared memory is needed between the hosts: while the sheet
# is tracked only the crop around the trackers' predicted quads (transport.crop),
# whole frames while initialising. scripts/multihost runs this file on three
# network namespaces (docs/multihost.md).
#
# Exposure: LCM has no authentication. With ttl=1 every machine on the local
# network segment that joins the multicast group can read the frames and send
# commands to the projector. Use a dedicated interface or VLAN for the rig
# (or keep ttl=0 and one host); docs/reliability.md, "Network exposure".
lcm:
  # The explicit opt-in: without it a URL with ttl > 0 is a config error.
  multi_host: true
  url: udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304
  bulk_url: udpm://239.255.76.67:7668?ttl=1&recv_buf_size=16777216

run:
  duration_s: 5
  seed: 1

transport:
  mode: inline           # pixels in the message: the trackers are on another host
  crop: {enabled: true, margin_px: 25, max_age_frames: 8}   # margin beyond the predicted quads: the trackers need 24

projector:
  init_rect_px: [351.5, 223.5, 320, 320]

controller:
  type: predictive

rig:
  clock: lockstep
  motion: circular
  # the rig waits for the trackers on the other host too
  wait_for: [capture, surface_tracker, fiducial_tracker, controller, projector]

realtime:                # SCHED_FIFO for every service in real time, as configs/sim.yaml (docs/realtime.md,
  priority: 10           # "Scheduling"); refused without root (a warning, normal scheduling). Measured on
                         # two namespaces, 8 s: 2 dropped and p50 0.79 ms capture-to-command with it, 142
                         # dropped, 16 lost and 1.18 ms without (docs/multihost.md)

supervisor:
  reinit:
    owner: rig             # the supervisor that runs re-initialisation after loss (the other one only reports)
    on_owner_lost: safe    # the owner's status silent for owner_lost_after_s: safe | takeover (docs/multihost.md, "Failover")
    owner_lost_after_s: 1.5

# In pipeline order: a service's upstream for the supervisor's progress rule
# is the one before it here, and that rule applies only when both run on the
# same host (the controller's upstream is the other host's fiducial_tracker).
services:
  - {name: rig_sim, host: rig, argv: ["${bin}/stickies-rig-sim"], main: true}
  - {name: capture, host: rig, argv: ["${bin}/stickies-capture"]}
  - {name: surface_tracker, host: vision, argv: ["${bin}/stickies-surface-tracker"]}
  - {name: fiducial_tracker, host: vision, argv: ["${bin}/stickies-fiducial-tracker"]}
  - {name: controller, host: rig, argv: ["${bin}/stickies-controller"]}
  - {name: projector, host: rig, argv: ["${bin}/stickies-projector"]}

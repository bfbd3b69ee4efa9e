# The paper's first application: a video on a sheet of paper moving on the
# 4 Hz circle. Overlay on configs/sim.yaml: `scripts/app paper_video`
# (scripts/app merges the two and makes the video file at run time with
# stickies-app-assets, so no video is committed).
run:
  duration_s: 3
projector:
  content:
    source: video
    video: out/apps/assets/paper_video.avi   # made by scripts/app
    width: 256
    height: 256
    sequence: paper4      # the paper's 4-bit colour sequence, F/~F every 6th binary frame
    content_level: 1.0
    fiducial_level: 1.0
rig:
  motion: circular
  texture: /usr/share/doc/opencv-doc/examples/data/graf1.png
  observer_every: 10      # 40 fps observer video
  observer_gain: 5.0      # the 4-bit sequence puts out 0.21 of full light per channel: the eye adapts
  observer_ambient_dn: 8  # a dark room (white paper unlit: 8 of the camera's 60 DN)

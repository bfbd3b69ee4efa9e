# A map with annotation anchors that follow places on it (the paper's Map
# stand-in, xplanet's earth.jpg, 2048 x 1024 equirectangular: texel x =
# (lon + 180) / 360 * 2048 - 0.5, y = (90 - lat) / 180 * 1024 - 0.5). The
# content is dark except its border, so the lit markers and labels are the
# annotations. `scripts/app map_annotations`.
run:
  duration_s: 3
projector:
  content:
    source: image
    image: out/apps/assets/map_frame.png    # made by scripts/app (black, thin border)
    width: 256
    height: 256
    sequence: paper4
    annotations:
      radius_px: 16       # projector px (about a third of that in the camera)
      anchors:
        - {label: London, texel: [1023.5, 219.5], colour: [80, 255, 255]}
        - {label: Cairo, texel: [1201.0, 341.2], colour: [80, 255, 80]}
        - {label: Lagos, texel: [1042.8, 474.5], colour: [255, 160, 80]}
        - {label: Cape Town, texel: [1128.2, 704.4], colour: [80, 80, 255]}
        - {label: Moscow, texel: [1237.4, 194.1], colour: [255, 80, 255]}
        - {label: Rio, texel: [777.7, 641.7], colour: [80, 200, 255]}
rig:
  motion: shake
  texture: /usr/share/xplanet/images/earth.jpg
  plane:
    width_mm: 300         # 300 x 150 mm: the 120 mm content square fits
  observer_every: 10
  observer_gain: 5.0
  observer_ambient_dn: 8

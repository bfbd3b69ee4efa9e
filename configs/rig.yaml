# The virtual rig (common/rig, docs/rig.md): camera, projector, the moving
# textured sheet and the image formation. Every key is optional; the values
# below are the built-in defaults. Unknown keys inside camera / projector /
# plane / render / motion are errors (a typo must not fall back silently).
#
# Frames: world = the projector's rest frame, origin at its centre of
# projection, x right, y down, z forward (towards the scene), mm.
# Pixels: pixel (i, j) has its centre at (i, j).
# Relative paths are relative to this file's directory.
rig:
  camera:
    width_px: 640
    height_px: 480
    # Lens: focal length (mm) and pixel pitch (um) give f = 3.5 / 0.0048 = 729.2 px
    # (the paper's Basler acA640-750um with a 3.5 mm lens). Alternatively give
    # fx_px (and fy_px) instead of focal_mm / pixel_um.
    focal_mm: 3.5
    pixel_um: 4.8
    # cx_px / cy_px: principal point, default the image centre ((w-1)/2, (h-1)/2).
    # Extrinsics: centre of projection (world, mm) and either a point on the
    # optical axis (look_at_mm, image x kept horizontal, plus roll_deg about
    # the axis) or a camera->world rotation rotation_deg: [roll, pitch, yaw]
    # (Rz(yaw) Ry(pitch) Rx(roll), degrees).
    position_mm: [100, 0, 0]     # 100 mm to the right of the projector
    look_at_mm: [0, 0, 600]      # toed in onto the sheet's rest centre
    roll_deg: 0
    # Camera motion: an offset of its rest pose over time, about its own
    # centre; same types as plane.motion below.
    motion:
      type: static

  projector:
    width_px: 1024               # XGA DMD (DLP7000)
    height_px: 768
    fx_px: 1600                  # throw ratio 1.56: a 120 mm quad at 600 mm spans 320 px
    fy_px: 1600
    cx_px: 511.5
    cy_px: 383.5
    position_mm: [0, 0, 0]       # the world origin
    rotation_deg: [0, 0, 0]

  plane:
    # Any image OpenCV reads; colour becomes luminance.
    texture: /usr/share/doc/opencv-doc/examples/data/graf1.png
    texture_encoding: srgb       # srgb: decode to linear reflectance; linear: values are reflectance
    black_level: 0.04            # a print: black toner on copier paper reflects ~4% of the white (ours)
    width_mm: 200                # the sheet's width; height = width * rows / cols (160 mm for graf1)
    # The content area whose corners are the surface corners:
    # [x_mm, y_mm, width_mm, height_mm] in plane coordinates (origin at the
    # sheet's centre, x right, y down). Must lie on the sheet.
    content_rect_mm: [-60, -60, 120, 120]
    # Rest pose of the sheet's centre in the world, and its rotation
    # [roll, pitch, yaw] in degrees (Rz Ry Rx), facing the projector.
    position_mm: [0, 0, 600]
    rotation_deg: [0, 0, 0]
    # Motion: an offset of the rest pose over time (x right, y down, z away
    # from the projector, mm; rotations about the sheet's centre, deg).
    #   static
    #   circular: frequency_hz (4), radius_mm (20)       circle in the x-y plane
    #   shake:    frequency_hz (6), amplitude_mm (15)    vertical, y = A sin(2 pi f t)
    #   spin:     frequency_hz (4), amplitude_deg (30)   about the vertical axis (pitch)
    #   random:   seed (1), components (6), max_frequency_hz (2),
    #             amplitude_mm ([15, 15, 10]), amplitude_deg ([10, 10, 10])
    #   csv:      path (header t_s,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg;
    #             linear interpolation, clamped outside the time range)
    motion:
      type: static

  render:
    ambient_dn: 60               # white paper, unlit (paper sec. 5: ~60)
    projector_dn: 90             # added on white paper by a lit pixel (lit ~150)
    gain: 1.0                    # exposure x analogue gain, relative to the above
    background_dn: 10            # where the camera does not see the sheet
    blur_sigma_px: 0.6           # optical blur, Gaussian sigma in camera px; 0 = off
    noise: true
    shot_noise_dn_per_electron: 0.05   # shot-noise variance = this x signal (DN^2)
    read_noise_dn: 1.0                 # read-noise standard deviation (DN)
    seed: 1                            # same seed + frame sequence = same image
    projector_samples: 4         # 1: nearest projector pixel; 4: 2x2 supersampling. 4 keeps projected
                                 # edges within 0.09 px of their true place (1: up to 0.59 px), which the
                                 # fiducial accuracy figures need (docs/rig.md)

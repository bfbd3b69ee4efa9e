# Tracker settings (common/tracking/tracking_config.h). Every key is optional;
# the values below are the defaults. Units: template px unless named.

# Fiducial grid lines on both axes, quad-normalised (0 and 1 are the fiducial
# corners). Default: a 4x4 board whose outer ring is half as wide as the inner
# cells (docs/tracking.md).
fiducial_layout: [0.0, 0.16666666666666666, 0.5, 0.8333333333333334, 1.0]

surface:
  iterations: 8          # ESM iterations per frame (paper: 8)
  pixel_selection: true  # eroded lit cells of the fiducial only
  gain: true             # uniform gain to the template mean
  erosion_px: 4.0        # must exceed the inter-frame motion of the mask
  stop_step_px: 0.001    # camera px; stop iterating below this corner motion
  min_pixels: 64

fiducial:
  template_size: 48
  iterations: 5                    # paper: 5
  low_ambient_threshold: 16.0      # 8-bit I-bar below this: fallback
  low_ambient_mode: divide_by_iplus  # or gain_adapted (the paper's)
  template_blur_sigma: 0.0         # > 0 biases the corners inward (docs/tracking.md)
  inverse_variance_weights: true   # weight pixels by (I-/I-bar)^2 (ours)
  fine_divisor: false              # divide by 224 px templates: ~0.03 px better, ~20% slower
  divisor_resample_px: 0.2         # re-sample I- only after the estimate moved this far (camera px)
  forward_iterations: 0            # last iterations with the image-only Jacobian (measured: no gain)
  stop_step_px: 0.001
  min_pixels: 64

init:
  dictionary: DICT_4X4_50
  marker_id: 0
  template_size: 112
  min_contrast: 8.0      # 8-bit WHITE - BLACK below this is background
  motion_compensation: true         # sample I+ / I- where the marker's sheet points were (tracking/init_motion.h)
  max_motion_inconsistency_px: 1.5  # unsteady motion across the init frames: the attempt fails

loss:
  max_residual: 40.0          # surface photometric RMS, 8-bit
  max_disagreement_px: 12.0   # surface vs fiducial corners, camera px
  frames: 5                   # consecutive bad frames before LOST
  min_area: 64.0              # camera px^2

lock:
  min_ncc: 0.8   # surface lock vs its template over the pixels ESM used; below: doubtful (0 = off)
  frames: 3      # consecutive doubtful frames: a wrong lock, answered untracked (a loss)

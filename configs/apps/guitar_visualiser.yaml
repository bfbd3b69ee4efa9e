# An audio visualiser on a guitar-shaped surface: the spectrum of a WAV
# file (a sox-made plucked-string riff, made by scripts/app) animated in
# sync with the simulated time, on a print cut to a guitar's outline
# (python3-skimage page.png, the Text stand-in, turned upright and cut by
# stickies-app-assets guitar: dark outside the body, so the content is
# seen only where the guitar is). The guitar spins (4 Hz, +-30 deg).
# `scripts/app guitar_visualiser`.
run:
  duration_s: 3
projector:
  content:
    source: audio_spectrum
    audio: out/apps/assets/guitar_riff.wav   # made by scripts/app (sox)
    bands: 16
    width: 256
    height: 256
    sequence: paper4
rig:
  motion: spin
  texture: out/apps/assets/guitar.png        # made by scripts/app
  plane:
    width_mm: 130         # the upright Text print: 130 x 261 mm, the whole guitar in view
  observer_every: 10
  observer_gain: 5.0
  observer_ambient_dn: 8

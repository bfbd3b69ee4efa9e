# An audio visualiser on a guitar-shaped surface: the spectrum of a WAV
# file (a sox-made plucked-string riff, made by scripts/app) animated in
# sync with the simulated time, on a print cut to a guitar's outline
# (stickies-app-assets guitar: dark outside the body, so the content is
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
    width_mm: 200
  observer_every: 10
  observer_gain: 5.0
  observer_ambient_dn: 8

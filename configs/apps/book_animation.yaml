# Animation on a book cover that is tilted and spun (the paper's book):
# a generated animation (colour wheel, ball, clock) on the Lenna stand-in
# (python3-skimage astronaut.png) as the cover picture, the
# cover tilting back and forth and turning in its plane (a CSV trajectory
# that scripts/app writes). `scripts/app book_animation`.
run:
  duration_s: 3
projector:
  content:
    source: animation
    animation_period_s: 2
    width: 256
    height: 256
    sequence: paper4
rig:
  trajectory: out/apps/assets/book_animation.csv  # made by scripts/app
  texture: /usr/lib/python3/dist-packages/skimage/data/astronaut.png
  observer_every: 10
  observer_gain: 5.0
  observer_ambient_dn: 8

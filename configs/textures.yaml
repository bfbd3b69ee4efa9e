# Stand-in textures for the paper's four surfaces, installed by scripts/setup
# from Debian packages (not copied into the repository). Any image file works:
# stickies-eval --texture NAME=FILE.
textures:
  text: /usr/lib/python3/dist-packages/skimage/data/page.png        # python3-skimage
  map: /usr/share/xplanet/images/earth.jpg                          # xplanet-images
  lenna: /usr/lib/python3/dist-packages/skimage/data/astronaut.png  # python3-skimage (usual stand-in)
  graffiti: /usr/share/doc/opencv-doc/examples/data/graf1.png       # opencv-doc

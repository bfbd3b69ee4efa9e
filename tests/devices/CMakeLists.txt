# The device backends against fakes (label "devices"): the Aravis
# camera against Aravis's fake GigE camera, the USB projector against a
# umockdev-played board, the window projector under Xvfb, and the twin (all
# hardware backends against emulated devices). One folder each.
add_subdirectory(camera)
add_subdirectory(usb)
add_subdirectory(window)
add_subdirectory(twin)

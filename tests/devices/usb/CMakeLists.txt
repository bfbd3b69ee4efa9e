# Tests of the usb backend (label "devices").

# Tests of the camera backend (label "devices").

# Tests of the window backend (label "devices").

#pragma once
// The initialiser run once on a synthetic init set before a tracker starts:
// the first initialise() in a process pays OpenCV's first-use costs (the
// ArUco dictionary and detector, the allocations of every image it makes):
// in the loop the first real initialisation took 45-47 ms against 23 ms for
// the same four frames again (docs/multihost.md, "Start-up"). While it runs
// the tracker answers nothing and the frames queue, so a service pays it at
// start-up instead.
//
// The set: a textured sheet filling the centre of a width x height image,
// lit (WHITE), dark (BLACK), and with the marker of `cfg` drawn onto it and
// inverted (ARUCO, ARUCO_INV); the projector rectangle is the marker's quad.
// Pure code: no LCM, no clock.
#include "tracking/initialiser.h"

namespace stickies {

/// Initialises once on the synthetic set (width, height >= 64 px); true when
/// the marker was found (false: the warm-up did not exercise every step).
bool warmUpInitialiser(const InitConfig& cfg, int width = 640, int height = 480);

}  // namespace stickies

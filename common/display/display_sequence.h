#pragma once
// Which picture an ordinary display shows at each refresh: a DMD's binary
// frame sequence (content, with every n-th frame a fiducial slot), slowed
// down to the display's refresh rate. At 60 Hz the fiducial slots are 16 ms
// flashes a person sees (a 2400 Hz DMD hides them); see docs/window-projector.md.
#include <cstdint>

#include "rig/patterns.h"
#include "rig/projector_timeline.h"

namespace stickies::display {

/// `fiducial_every` n >= 1: refreshes n-1, 2n-1, ... are fiducial slots and
/// the rest content (n = 1: fiducial slots only); n = 0: content only.
/// Fiducial slot k (counted from refresh 0) shows rig::patternAt(s, k): F / ~F
/// alternating in kTrack, the init cycle from s.mode_since (in fiducial
/// slots) in kInit, black when blank. `refresh` >= 0.
rig::PatternKind sequencePattern(const rig::ShownState& s, int64_t refresh, int fiducial_every);

/// The fiducial slot a refresh belongs to (the unit of ShownState::mode_since
/// for sequencePattern); 0 when fiducial_every is 0.
int64_t fiducialSlotOf(int64_t refresh, int fiducial_every);

}  // namespace stickies::display

#include "display/display_sequence.h"

#include "display/projector_picture.h"

namespace stickies::display {

int64_t fiducialSlotOf(int64_t refresh, int fiducial_every) {
  return fiducial_every > 0 ? refresh / fiducial_every : 0;
}

rig::PatternKind sequencePattern(const rig::ShownState& s, int64_t refresh, int fiducial_every) {
  if (fiducial_every <= 0 || refresh % fiducial_every != fiducial_every - 1) return rig::PatternKind::kContent;
  return patternKindOf(rig::patternAt(s, fiducialSlotOf(refresh, fiducial_every)));
}

}  // namespace stickies::display

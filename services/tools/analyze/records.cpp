#include "records.h"

#include "stickies/fiducial_t.hpp"
#include "stickies/surface_t.hpp"

namespace stickies::analyze {

bool SurfaceRecord::tracked() const { return status == surface_t::STATUS_TRACKED; }

bool SurfaceRecord::hasCorners() const {
  return status == surface_t::STATUS_TRACKED || status == surface_t::STATUS_INIT_OK;
}

bool FiducialRecord::tracked() const { return status == fiducial_t::STATUS_TRACKED; }

int8_t FrameRecord::pattern() const {
  if (truth) return truth->pattern;
  return capture ? capture->pattern : int8_t{-1};
}

}  // namespace stickies::analyze

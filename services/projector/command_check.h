#pragma once
// What the projector refuses to show: a command is checked before any
// backend sees it. Pure, so that tests can feed it garbage.
#include <string>

#include "geometry/quad.h"
#include "stickies/projector_cmd_t.hpp"

namespace stickies::projector {

struct CommandLimits {
  double width_px = 1024, height_px = 768;  ///< projector image
  double margin_px = 0.0;                   ///< how far a corner may lie outside it
  double min_area_px2 = 100.0;
};

/// Empty when `cmd` may be shown, else why not.
std::string checkCommand(const projector_cmd_t& cmd, const CommandLimits& limits);

}  // namespace stickies::projector

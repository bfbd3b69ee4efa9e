#pragma once
// Settings the tracker services and stickies-replay read alike.
#include "util/config.h"

namespace stickies::support {

/// `<section>.roi_margin_px`: camera pixels around the quads that the trackers
/// convert for ESM (default 24); ConfigError naming the key outside [4, 512].
inline int parseRoiMargin(const Config& root, const char* section) {
  const Config c = root.sectionOr(section);
  const int margin = c.get<int>("roi_margin_px", 24);
  if (margin < 4 || margin > 512) throw ConfigError(c.where("roi_margin_px") + ": must be in [4, 512]");
  return margin;
}

}  // namespace stickies::support

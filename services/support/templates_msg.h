#pragma once
// templates_t (STICKIES_TEMPLATES) <-> TrackingTemplates, shared by the
// trackers that publish or receive templates and by stickies-replay, so
// that every one of them rebuilds exactly the same templates from a message.
//
// The message carries I+ and I- at the template size (float, bit-exact) and
// their means; the 2x "fine" divisor templates are not carried and are
// rebuilt by bilinear resize (the initialiser samples them from the camera
// image instead, so they differ slightly from the initialiser's: only
// tracking.fiducial.fine_divisor uses them).
#include <optional>
#include <string>

#include "stickies/templates_t.hpp"
#include "tracking/templates.h"

namespace stickies::support {

/// TrackingTemplates from the message; nullopt and `*why` (if given) when
/// malformed (sizes, non-finite values, invalid quad).
std::optional<TrackingTemplates> templatesFromMessage(const templates_t& m, std::string* why = nullptr);

/// Fills the template fields of `m` (size, n, iplus, iminus, their means,
/// surface_corners) from `t`; the other fields (id, seq, times, rectangles,
/// h_pc) are left as they are. False (and `m` untouched) for templates that
/// are not square CV_32FC1 of a size the message can carry.
bool templatesToMessage(const TrackingTemplates& t, templates_t& m);

}  // namespace stickies::support

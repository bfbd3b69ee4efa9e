#pragma once
// The shown-state history (device/shown_history.h) on the wire:
// projector_state_t.shown, and the sim device's status as a device report.
#include "device/shown_history.h"
#include "stickies/projector_device_status_t.hpp"
#include "stickies/projector_state_t.hpp"

namespace stickies::support {

/// Writes `h` into m.shown, shown_count, shown_known_to, shown_known_to_utime and shown_epoch.
void fillShown(const device::ShownHistory& h, projector_state_t& m);
/// The history in `m`, or (`out` untouched) why it is malformed: a count
/// that disagrees with the entries, a mode that is not TRACK, INIT, BLANK or
/// TEST, non-finite corners, entries not in order of first binary frame or
/// after shown_known_to. nullptr when it is well formed.
const char* shownHistoryOf(const projector_state_t& m, device::ShownHistory& out);
/// The sim device's status as a device report, received at `utime`; false for
/// a mode out of range (HOLD included).
bool deviceReportOf(const projector_device_status_t& m, int64_t utime, device::DeviceReport& out);

}  // namespace stickies::support

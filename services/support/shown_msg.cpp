#include "support/shown_msg.h"

#include <cmath>

#include "support/convert.h"

namespace stickies::support {
namespace {

bool modeOf(int8_t code, device::BoardMode& out) {
  if (code < 0 || code >= static_cast<int8_t>(device::kModeCount) ||
      code == static_cast<int8_t>(device::BoardMode::kHold))
    return false;
  out = static_cast<device::BoardMode>(code);
  return true;
}

bool finite(const double (&c)[4][2]) {
  for (const auto& p : c)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) return false;
  return true;
}

}  // namespace

void fillShown(const device::ShownHistory& h, projector_state_t& m) {
  m.shown_count = static_cast<int32_t>(h.entries.size());
  m.shown.resize(h.entries.size());
  for (size_t i = 0; i < h.entries.size(); ++i) {
    const device::ShownEntry& e = h.entries[i];
    shown_state_t& s = m.shown[i];
    s.mode = static_cast<int8_t>(e.mode);
    s.cmd_seq = e.cmd_seq;
    s.first_binary_frame = e.first_binary_frame;
    s.sequence_start_binary_frame = e.sequence_start_binary_frame;
    s.utime = e.utime;
    fromQuad(e.fiducial, s.fiducial_corners);
    fromQuad(e.init_rect, s.init_rect);
  }
  m.shown_known_to = h.known_to;
  m.shown_known_to_utime = h.known_to_utime;
  m.shown_epoch = h.epoch;
}

const char* shownHistoryOf(const projector_state_t& m, device::ShownHistory& out) {
  if (m.shown_count < 0 || static_cast<size_t>(m.shown_count) != m.shown.size()) return "count";
  device::ShownHistory h;
  h.known_to = m.shown_known_to;
  h.known_to_utime = m.shown_known_to_utime;
  h.epoch = m.shown_epoch;
  for (const shown_state_t& s : m.shown) {
    device::ShownEntry e;
    if (!modeOf(s.mode, e.mode)) return "an entry's mode is not TRACK, INIT, BLANK or TEST";
    if (!finite(s.fiducial_corners) || !finite(s.init_rect)) return "an entry's corners are not finite";
    if (!h.entries.empty() && s.first_binary_frame < h.entries.back().first_binary_frame)
      return "entries not in order of first binary frame";
    if (s.first_binary_frame < 0 || s.first_binary_frame >= h.known_to)
      return "an entry's first binary frame is negative or not reported yet";
    e.cmd_seq = s.cmd_seq;
    e.first_binary_frame = s.first_binary_frame;
    e.sequence_start_binary_frame = s.sequence_start_binary_frame;
    e.utime = s.utime;
    e.fiducial = toQuad(s.fiducial_corners);
    e.init_rect = toQuad(s.init_rect);
    h.entries.push_back(e);
  }
  out = std::move(h);
  return nullptr;
}

bool deviceReportOf(const projector_device_status_t& m, int64_t utime, device::DeviceReport& out) {
  device::BoardMode mode{};
  if (!modeOf(m.mode, mode)) return false;
  out.utime = utime;
  out.binary_frame = m.binary_frame;
  out.mode = mode;
  out.cmd_seq = m.cmd_seq;
  out.first_binary_frame = m.first_binary_frame;
  out.sequence_start_binary_frame = m.sequence_start_binary_frame;
  return true;
}

}  // namespace stickies::support

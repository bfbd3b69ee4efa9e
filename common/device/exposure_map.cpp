#include "device/exposure_map.h"

#include <cmath>
#include <cstdlib>

namespace stickies::device {
namespace {

int64_t floorDiv(int64_t a, int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

MapResult unknown(UnknownReason r) {
  MapResult m;
  m.reason = r;
  return m;
}

}  // namespace

const char* toString(UnknownReason r) {
  switch (r) {
    case UnknownReason::kNone: return "none";
    case UnknownReason::kNoCounterOrTime: return "no frame counter and no time stamp";
    case UnknownReason::kNoReport: return "no device report yet";
    case UnknownReason::kBeforeHistory: return "older than the shown states kept";
    case UnknownReason::kCounterClockMismatch: return "frame counter and time stamp disagree (missed trigger?)";
    case UnknownReason::kNotReported: return "the device did not report that binary frame in time";
    case UnknownReason::kReportsLost: return "the device's reports of that time were lost";
  }
  return "?";
}

std::optional<int64_t> slotAtTime(const ShownHistory& h, int64_t utime, const ExposureMapConfig& c) {
  if (h.known_to < 0) return std::nullopt;
  const double binary = static_cast<double>(h.known_to - 1) +
                        static_cast<double>(utime - h.known_to_utime) * 1e-6 * c.binary_fps;
  return static_cast<int64_t>(std::llround(binary / c.binary_per_camera));
}

FramePattern patternInSlot(const ShownEntry& e, int64_t slot, int binary_per_camera) {
  const int64_t n = slot - floorDiv(e.sequence_start_binary_frame, binary_per_camera);
  switch (e.mode) {
    case BoardMode::kTrack: return (n % 2 == 0) ? FramePattern::kF : FramePattern::kNotF;
    case BoardMode::kInit: {
      static constexpr FramePattern kCycle[4] = {FramePattern::kWhite, FramePattern::kBlack, FramePattern::kAruco,
                                                 FramePattern::kArucoInv};
      return kCycle[static_cast<size_t>((n % 4 + 4) % 4)];
    }
    default: return FramePattern::kBlank;
  }
}

MapResult mapExposure(const ShownHistory& h, const Exposure& x, const ExposureMapConfig& c) {
  if (!x.slot && !x.utime) return unknown(UnknownReason::kNoCounterOrTime);
  if (h.known_to < 0 || h.entries.empty()) return unknown(UnknownReason::kNoReport);
  int64_t slot = 0;
  if (x.slot) {
    slot = *x.slot;
    if (x.utime) {
      const double binary = static_cast<double>(h.known_to - 1) +
                            static_cast<double>(*x.utime - h.known_to_utime) * 1e-6 * c.binary_fps;
      if (std::abs(binary / c.binary_per_camera - static_cast<double>(slot)) > c.max_slot_disagreement)
        return unknown(UnknownReason::kCounterClockMismatch);
    }
  } else {
    slot = *slotAtTime(h, *x.utime, c);
  }
  const int64_t binary = slot * c.binary_per_camera;
  MapResult m;
  m.slot = slot;
  if (binary >= h.known_to) {
    m.status = MapStatus::kNotYet;
    return m;
  }
  for (auto it = h.entries.rbegin(); it != h.entries.rend(); ++it) {
    if (it->first_binary_frame > binary) continue;
    if (it->unreported) return unknown(UnknownReason::kReportsLost);
    m.status = MapStatus::kShown;
    m.entry = *it;
    m.pattern = patternInSlot(*it, slot, c.binary_per_camera);
    return m;
  }
  return unknown(UnknownReason::kBeforeHistory);
}

std::optional<int64_t> slotFromFrameId(uint64_t raw, int64_t offset, const ShownHistory& h,
                                       const ExposureMapConfig& c) {
  constexpr int64_t kIds = 65535;
  if (raw < 1 || raw > static_cast<uint64_t>(kIds) || h.known_to < 0) return std::nullopt;
  const int64_t ref = floorDiv(h.known_to - 1, c.binary_per_camera);  // the last reported slot
  const int64_t want = static_cast<int64_t>(raw) - 1;                 // (slot - offset) mod kIds
  const int64_t have = ((ref - offset) % kIds + kIds) % kIds;
  int64_t d = want - have;  // move ref by d (mod kIds) to the nearest such slot
  if (d > kIds / 2) d -= kIds;
  if (d < -kIds / 2) d += kIds;
  return ref + d;
}

}  // namespace stickies::device

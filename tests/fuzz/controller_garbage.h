#pragma once
// Garbage for the controller (tests/fuzz/fuzz_controller.cpp and
// tests/fuzz/test_controller_garbage.cpp): a sequence of STICKIES_MODE,
// STICKIES_TEMPLATES and STICKIES_FIDUCIAL messages made from bytes, fed to
// ControllerLogic; every command it answers goes through the projector's
// checkCommand, and what the projector would hand to its backend is
// checked: finite corners, a convex quad of the right orientation inside
// the projector image, a finite content homography that puts the content on
// those corners.
#include <cmath>
#include <cstring>
#include <string>

#include "command_check.h"
#include "controller_logic.h"
#include "geometry/homography.h"
#include "support/convert.h"

namespace stickies::fuzz {

/// Reads fields from the input; past its end every read is 0.
class ByteReader {
 public:
  ByteReader(const uint8_t* d, size_t n) : d_(d), n_(n) {}
  bool done() const { return pos_ >= n_; }
  uint8_t u8() { return pos_ < n_ ? d_[pos_++] : 0; }
  uint64_t u64() {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | u8();
    return v;
  }
  /// A double that is often something interesting: a plausible projector
  /// coordinate, one near the last, 0, NaN, +-Inf, huge, denormal, or raw bits.
  double coord(double near) {
    switch (u8() % 10) {
      case 0: return std::nan("");
      case 1: return (u8() & 1) ? INFINITY : -INFINITY;
      case 2: return (u8() & 1) ? 1e300 : -1e300;
      case 3: return 0.0;
      case 4: return 4.9e-324;
      case 5: {
        const uint64_t b = u64();
        double v;
        std::memcpy(&v, &b, sizeof v);
        return v;
      }
      case 6: case 7: return near + (static_cast<int>(u8()) - 128) * 0.25;
      default: return (u8() << 8 | u8()) % 1400 - 200.0;  // -200 .. 1200: inside and outside 1024x768
    }
  }
  void quad(double (&c)[4][2], const double (&near)[4][2]) {
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 2; ++k) c[i][k] = coord(near[i][k]);
  }

 private:
  const uint8_t* d_;
  size_t n_, pos_ = 0;
};

struct GarbageStats {
  int64_t commands = 0, track = 0, accepted_track = 0, rejected = 0;
};

/// Whether a command the projector accepted is safe to show: what every
/// backend may rely on. Empty when it is, else what is wrong.
inline std::string unsafeForBackend(const projector_cmd_t& c, const projector::CommandLimits& l) {
  if (c.mode != projector_cmd_t::MODE_TRACK && c.mode != projector_cmd_t::MODE_INIT) return {};
  const Quad q = support::toQuad(c.mode == projector_cmd_t::MODE_TRACK ? c.fiducial_corners : c.init_rect);
  if (!support::allFinite(q)) return "corners not finite";
  QuadLimits ql;
  ql.image_width = l.width_px;
  ql.image_height = l.height_px;
  ql.margin = l.margin_px;
  ql.min_area = l.min_area_px2;
  if (checkQuad(q, ql) != QuadStatus::kOk) return "not a valid quad inside the image";
  if (!(signedArea(q) > 0)) return "mirrored quad";
  if (c.mode == projector_cmd_t::MODE_TRACK) {
    const Mat3 h = support::toMat3(c.content_h);
    if (!h.allFinite()) return "content homography not finite";
    const Quad unit = unitSquare();
    for (int i = 0; i < 4; ++i) {
      const Vec2 p = applyH(h, unit[i]);
      if (!p.allFinite() || (p - q[i]).norm() > 0.5) return "content homography off the corners";
    }
  }
  return {};
}

/// Feeds the messages made from `data` to a fresh controller; calls
/// `on_unsafe(why)` for every accepted command that is not safe.
template <typename OnUnsafe>
GarbageStats feedController(const uint8_t* data, size_t size, const control::ControllerConfig& cc, OnUnsafe on_unsafe) {
  projector::CommandLimits pl;  // 1024 x 768, the projector's defaults
  QuadLimits ql;
  ql.image_width = pl.width_px;
  ql.image_height = pl.height_px;
  ql.margin = 0.0;
  ql.min_area = 100.0;
  controller::ControllerLogic logic(cc, ql);
  ByteReader r(data, size);
  GarbageStats st;
  const double rect[4][2] = {{312, 184}, {712, 184}, {712, 584}, {312, 584}};
  double last[4][2];
  std::memcpy(last, rect, sizeof last);
  int64_t seq = 0, templates_id = 1;
  for (int step = 0; step < 4096 && !r.done(); ++step) {
    const uint8_t kind = r.u8();
    if (kind % 16 == 0) {
      mode_t m{};
      m.mode = static_cast<int8_t>(r.u8() % 4);
      m.request_id = static_cast<int64_t>(r.u8() % 8) - 1;
      r.quad(m.rect, rect);
      logic.onMode(m);
    } else if (kind % 16 == 1) {
      templates_t t{};
      templates_id = r.u8() % 4;
      t.id = templates_id;
      t.seq = seq + static_cast<int64_t>(r.u8() % 4) - 1;
      t.request_id = static_cast<int64_t>(r.u8() % 8) - 1;
      t.resume = (r.u8() & 3) == 0;
      r.quad(t.projector_rect, rect);
      logic.onTemplates(t);
    } else {
      fiducial_t f{};
      seq += 1 + (r.u8() % 8 == 0 ? static_cast<int64_t>(r.u8()) : 0);
      f.seq = seq;
      f.templates_id = (r.u8() % 8 == 0) ? r.u8() % 4 : templates_id;
      f.status = (r.u8() % 8 == 0) ? static_cast<int8_t>(r.u8() % 6) : fiducial_t::STATUS_TRACKED;
      f.tracking_state = (r.u8() % 16 == 0) ? static_cast<int8_t>(r.u8() % 3) : fiducial_t::TRACKING_OK;
      // Camera-side corners near a plausible view, projector-side near the last command.
      r.quad(f.corners, last);
      r.quad(f.surface_corners, last);
      r.quad(f.projector_corners, last);
      const projector_cmd_t& c = logic.onFiducial(f);
      ++st.commands;
      if (c.mode == projector_cmd_t::MODE_TRACK) {
        ++st.track;
        std::memcpy(last, c.fiducial_corners, sizeof last);
      }
      if (!projector::checkCommand(c, pl).empty()) {
        ++st.rejected;
        continue;
      }
      if (c.mode == projector_cmd_t::MODE_TRACK) ++st.accepted_track;
      const std::string why = unsafeForBackend(c, pl);
      if (!why.empty()) on_unsafe(why);
    }
  }
  return st;
}

}  // namespace stickies::fuzz

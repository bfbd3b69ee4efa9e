#pragma once
// A SurfaceTrackerLogic fed seeded synthetic frames (tests/support/synthetic.h)
// as inline frame_t, its answers recorded (tests/services/surface_tracker).
#include <cstring>
#include <vector>

#include "support/convert.h"
#include "surface_tracker_logic.h"
#include "synthetic.h"

namespace stickies::surface_tracker::test {

// Copies: gtest's EXPECT_EQ takes references, and the message constants have no definition to refer to.
constexpr int8_t kTracked = surface_t::STATUS_TRACKED, kFailed = surface_t::STATUS_FAILED,
                 kSkipped = surface_t::STATUS_SKIPPED, kInitOk = surface_t::STATUS_INIT_OK,
                 kInitWaiting = surface_t::STATUS_INIT_WAITING, kInitFailed = surface_t::STATUS_INIT_FAILED,
                 kDropped = surface_t::STATUS_FRAME_DROPPED;
constexpr int8_t kWhite = frame_t::PATTERN_WHITE, kBlack = frame_t::PATTERN_BLACK, kAruco = frame_t::PATTERN_ARUCO,
                 kArucoInv = frame_t::PATTERN_ARUCO_INV, kF = frame_t::PATTERN_F, kNotF = frame_t::PATTERN_NOT_F,
                 kBlank = frame_t::PATTERN_BLANK;

class RecordingOutput : public SurfaceTrackerOutput {
 public:
  void surface(surface_t& m) override { surfaces.push_back(m); }
  void templates(templates_t& m) override { sent.push_back(m); }
  std::vector<surface_t> surfaces;
  std::vector<templates_t> sent;
};

inline Now at(int64_t mono_us) { return {mono_us, 1700000000000000 + mono_us}; }

inline frame_t inlineFrame(int64_t seq, int8_t pattern, const cv::Mat& img, int64_t cmd_seq, const Quad& shown) {
  frame_t f{};
  f.seq = seq;
  f.exposure_utime = 1000 + seq;
  f.sim_time_us = seq * 2500;
  f.pattern = pattern;
  f.projector_cmd_seq = cmd_seq;
  support::fromQuad(shown, f.projector_corners);
  f.width = static_cast<int16_t>(img.cols);
  f.height = static_cast<int16_t>(img.rows);
  f.transport = frame_t::TRANSPORT_INLINE;
  f.roi_width = f.width;
  f.roi_height = f.height;
  f.data_size = img.cols * img.rows;
  f.data.assign(img.data, img.data + f.data_size);
  return f;
}

/// A sheet (seeded texture) at `surface` in a 640 x 480 camera, the init
/// marker and the fiducial drawn onto it (the projector's rectangle `rect`).
struct Scene {
  explicit Scene(uint64_t seed = 3) : texture(testing::proceduralTexture(512, seed)) {}
  cv::Mat texture;
  Quad surface = rectQuad(230, 150, 180, 180);
  Quad rect = rectQuad(351.5, 223.5, 320, 320);  ///< projector px

  cv::Mat render(testing::Light light, bool aruco = false, bool aruco_inv = false, uint64_t noise = 1,
                 Polarity polarity = Polarity::kF) const {
    testing::SceneSpec s;
    s.surface = s.fiducial = surface;
    s.light = light;
    s.aruco = aruco;
    s.aruco_inverted = aruco_inv;
    s.noise_seed = noise;
    s.polarity = polarity;
    return testing::renderScene(texture, s);
  }
  /// The four init frames from `first` on, in order and consecutive.
  std::vector<frame_t> initFrames(int64_t first, int64_t cmd_seq = -2) const {
    return {inlineFrame(first, kWhite, render(testing::Light::kAllOn, false, false, first), cmd_seq, rect),
            inlineFrame(first + 1, kBlack, render(testing::Light::kOff, false, false, first + 1), cmd_seq, rect),
            inlineFrame(first + 2, kAruco, render(testing::Light::kAllOn, true, false, first + 2), cmd_seq, rect),
            inlineFrame(first + 3, kArucoInv, render(testing::Light::kAllOn, true, true, first + 3), cmd_seq, rect)};
  }
  /// A fiducial frame: the fiducial drawn onto the sheet.
  frame_t fiducialFrame(int64_t seq, int64_t cmd_seq) const {
    const bool f = seq % 2 == 0;
    return inlineFrame(seq, f ? kF : kNotF,
                       render(testing::Light::kFiducial, false, false, seq, f ? Polarity::kF : Polarity::kNotF),
                       cmd_seq, rect);
  }
};

struct Tracker {
  explicit Tracker(SurfaceTrackerConfig c = config()) : logic(c, out, 1000) {}
  static SurfaceTrackerConfig config() {
    SurfaceTrackerConfig c;
    c.wait_fiducial_ms = 1000;
    return c;
  }
  void frame(const frame_t& f, int64_t mono_us = 0) { logic.onFrame(f, 0, at(mono_us)); }
  /// The fiducial service's answer for frame `seq` at `corners`.
  void fiducial(int64_t seq, const Quad& corners, int64_t templates_id, int64_t mono_us = 0,
                int8_t state = fiducial_t::TRACKING_OK, const Quad& drawn = rectQuad(351.5, 223.5, 320, 320)) {
    fiducial_t m{};
    m.seq = seq;
    m.templates_id = templates_id;
    m.status = fiducial_t::STATUS_TRACKED;
    m.tracking_state = state;
    support::fromQuad(corners, m.corners);
    support::fromQuad(drawn, m.projector_corners);
    logic.onFiducial(m, at(mono_us));
  }
  /// Runs an initialisation on `scene` from frame `first`; true when it succeeded.
  bool init(const Scene& scene, int64_t first) {
    for (const frame_t& f : scene.initFrames(first)) frame(f);
    return !out.surfaces.empty() && out.surfaces.back().status == kInitOk;
  }
  const surface_t& last() const { return out.surfaces.back(); }
  RecordingOutput out;
  SurfaceTrackerLogic logic;
};

inline mode_t initRequest(int64_t request_id, bool reacquire) {
  mode_t m{};
  m.mode = mode_t::MODE_INIT;
  m.request_id = request_id;
  m.reacquire = reacquire;
  m.source = "test";
  return m;
}

}  // namespace stickies::surface_tracker::test

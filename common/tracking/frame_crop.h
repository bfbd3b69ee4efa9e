#pragma once
// Which rectangle of a camera frame capture sends when the pixels travel in
// the message to trackers on another host (transport.mode: inline).
//
// While the surface is tracked: the bounding box of the quads the trackers
// will start from, predicted, grown by a margin and clipped to the image.
// For frame `seq` the surface tracker starts from its last tracked poses
// (of seq - 1 when it keeps up, older when it skipped frames) and the
// fiducial tracker from the surface of seq and its last fiducial; capture
// knows the answers of some frames before. So each quad is extrapolated
// from its last two answers at constant velocity per frame: the surface to
// seq - 1 and seq, the fiducial (when recent) to seq - 1. The box covers the
// last answers and those predictions (at a constant velocity, every pose in
// between). The margin is `margin_px` (which must exceed the
// trackers' roi_margin_px) plus twice the recent prediction error, at most
// `max_extra_px` more. The error is that of the crops themselves: when the
// surface or fiducial answer for a frame comes, its largest corner distance
// from the quad predicted for that frame when a crop was chosen (the
// surface for the crop of that frame, the fiducial for the crop of the next
// one; the fiducial follows the commands, which change speed when the sheet
// does); it decays by 10 % per surface answer. A re-initialisation forgets the velocities
// and the error.
//
// The whole frame otherwise: before the first tracked surface, from a
// re-initialisation request (MODE_INIT) until the surface is tracked in a
// frame taken after it, when the last tracked quad is older than
// max_age_frames or unusable, and for `full_frames` frames on request. A
// tracker that finds its quads outside a crop (onMissed) gets one whole
// frame, and the next crops a wider margin.
//
// Inputs in, rectangle out: no LCM, no clock; capture feeds it the surface_t
// / fiducial_t / mode_t it receives and asks once per frame.
#include <array>
#include <cstdint>

#include "geometry/quad.h"

namespace stickies {

/// A rectangle of the image, px: columns [x, x + width), rows [y, y + height).
struct CropRect {
  int x = 0, y = 0, width = 0, height = 0;
  bool full = true;  ///< the whole image (width x height of the frame)
  int64_t bytes() const { return static_cast<int64_t>(width) * height; }  ///< Mono8
};

struct CropSettings {
  /// px added on every side of the predicted quads' bounding box; must
  /// exceed the trackers' roi_margin_px (24 by default) by the tracking noise.
  int margin_px = 25;
  /// The most px the prediction error adds to margin_px.
  int max_extra_px = 32;
  /// A tracked quad older than this many frames (seq) gives a full frame.
  int64_t max_age_frames = 8;
};

class CropChooser {
 public:
  explicit CropChooser(const CropSettings& settings) : s_(settings) {}

  /// A surface answer for frame `seq`: `tracked` with its corners (camera px), or not.
  void onSurface(int64_t seq, bool tracked, const Quad& corners);
  /// A fiducial answer for frame `seq` (tracked: its corners, camera px).
  void onFiducial(int64_t seq, bool tracked, const Quad& corners);
  /// A tracker answered frame `seq` as dropped because its quads were not
  /// inside the crop: one whole frame next, and a wider margin after.
  void onMissed(int64_t seq);
  /// A re-initialisation started while frames up to `latest_seq` were sent:
  /// full frames until a surface is tracked in a later frame.
  void onInitRequest(int64_t latest_seq);
  /// The next `frames` frames whole (a tracker asked for one).
  void requestFull(int frames);

  /// The rectangle of frame `seq` (width x height px, both > 0) to send.
  /// Advances the count of requested full frames.
  CropRect choose(int64_t seq, int width, int height);

  /// The margin the next crop gets, px: margin_px plus the prediction error's share.
  int marginPx() const;
  /// The recent prediction error, px (decays by 10 % per surface answer).
  double predictionErrorPx() const { return error_px_; }

 private:
  /// The last two answers of one quad: its pose and velocity per frame.
  struct Track {
    int64_t seq = -1, prev_seq = -1;
    Quad last{}, prev{};
    /// Records an answer; false (ignored) for an older seq or bad corners.
    bool add(int64_t seq, const Quad& q, int64_t max_gap);
    /// `last` moved on at the velocity of the last two answers to frame `at`.
    Quad at(int64_t at_seq) const;
  };
  CropSettings s_;
  Track surface_, fiducial_;
  /// The surface predicted for the last frames cropped, by seq % size.
  struct Prediction {
    int64_t seq = -1;  ///< the frame predicted
    Quad quad{};
  };
  /// Raises the error to the largest corner distance of `q` from `predicted`.
  void observeError(const Quad& predicted, const Quad& q);
  std::array<Prediction, 32> predicted_surface_{}, predicted_fiducial_{};
  double error_px_ = 0;
  int64_t init_after_seq_ = -1;  ///< full frames until a surface tracked in a frame after this
  bool init_pending_ = false;
  int full_left_ = 0;
};

}  // namespace stickies

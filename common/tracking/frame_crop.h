#pragma once
// Which rectangle of a camera frame capture sends when the pixels travel in
// the message to trackers on another host (transport.mode: inline). While
// the surface is tracked: the bounding box of the trackers' last quads (the
// surface and, when recent, the fiducial), grown by a margin that covers the
// trackers' own ROI margin plus the motion until the answer, clipped to the
// image. The whole frame otherwise: before the first tracked surface, from a
// re-initialisation request (MODE_INIT) until the surface is tracked in a
// frame taken after it, when the last tracked quad is older than
// max_age_frames or unusable, and for `full_frames` frames on request.
//
// Inputs in, rectangle out: no LCM, no clock; capture feeds it the surface_t
// / fiducial_t / mode_t it receives and asks once per frame.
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
  /// px added on every side of the quads' bounding box; must exceed the
  /// trackers' roi_margin_px (24 by default) by the motion of a few frames.
  int margin_px = 40;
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
  /// A re-initialisation started while frames up to `latest_seq` were sent:
  /// full frames until a surface is tracked in a later frame.
  void onInitRequest(int64_t latest_seq);
  /// The next `frames` frames whole (a tracker asked for one).
  void requestFull(int frames);

  /// The rectangle of frame `seq` (width x height px, both > 0) to send.
  /// Advances the count of requested full frames.
  CropRect choose(int64_t seq, int width, int height);

 private:
  CropSettings s_;
  int64_t surface_seq_ = -1, fiducial_seq_ = -1;
  Quad surface_{}, fiducial_{};
  int64_t init_after_seq_ = -1;  ///< full frames until a surface tracked in a frame after this
  bool init_pending_ = false;
  int full_left_ = 0;
};

}  // namespace stickies

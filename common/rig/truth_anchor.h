#pragma once
// The sheet points the ground truth measures the alignment on: the texels
// that the init rectangle's corners lit in the ARUCO frame of the
// initialisation whose templates are in use. The trackers anchor to those
// physical points, so the true error is measured on them too. Before any
// initialisation there is no anchor (the truth then uses the content
// rectangle: rig::trueSurfaceCorners).
//
// An initialisation completes at its ARUCO_INV frame (templates_t.seq) and
// used the ARUCO frame just before it; the anchor looks back up to
// kLookBack frames for a recorded one. A re-acquisition finds the last
// initialisation's templates again and a resume republishes them: neither
// moves the anchor.
#include <array>
#include <cstdint>
#include <optional>

#include "geometry/quad.h"
#include "rig/scene.h"

namespace stickies::rig {

/// The texels (sheet points) that projector quad `projector_px` lights at
/// `g`; nullopt when the plane is not visible, a corner misses the sheet's
/// plane, or a result is not finite.
std::optional<Quad> litTexels(const FrameGeometry& g, const Quad& projector_px);

class TruthAnchor {
 public:
  /// ARUCO frames remembered: in real time the templates may come long after their ARUCO frame.
  static constexpr int64_t kHistory = 1024;
  /// Frames before templates_t.seq searched for the ARUCO frame.
  static constexpr int kLookBack = 4;

  /// What produced a templates message (templates_t.resume / .reacquired).
  enum class Templates : uint8_t { kInitialisation, kReacquisition, kResume };
  enum class Outcome : uint8_t {
    kAdopted,       ///< the anchor is now that initialisation's ARUCO frame
    kKept,          ///< a re-acquisition or resume: the anchor did not change
    kNoArucoFrame,  ///< no usable ARUCO frame recorded just before seq: the old anchor stays
  };

  /// An ARUCO exposure at camera frame `frame` (>= 0, increasing) and the
  /// texels its init rectangle lit (nullopt: none usable).
  void recordAruco(int64_t frame, const std::optional<Quad>& texels);

  /// Templates completed at camera frame `seq` (their ARUCO_INV frame).
  Outcome onTemplates(Templates kind, int64_t seq);

  /// The anchor's texels; null before the first adopted initialisation.
  const Quad* texels() const { return active_ ? &*active_ : nullptr; }

 private:
  struct Recorded {
    std::optional<int64_t> frame;  ///< the ARUCO frame in this slot; nullopt: none yet
    std::optional<Quad> texels;
  };
  std::array<Recorded, kHistory> history_{};
  std::optional<Quad> active_;
};

}  // namespace stickies::rig

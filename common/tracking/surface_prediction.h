#pragma once
// Where the sheet should be at a later frame, from the surface poses tracked
// before: the starts of a re-acquisition near the prediction
// (tracking/reacquire_near.h).
//
// The rule: of the last `kHistory` tracked poses (camera px, by frame seq),
// those within `kWindow` frames of the newest give each corner's velocity,
// (newest - oldest) / (their seq difference), in px per frame; over several
// frames, tracking noise (~0.1 px) hardly enters it, and a pose from before
// a gap (a loss) does not enter it at all.
// starts(seq) gives the newest pose moved on at that velocity to `seq`
// (at most max_frames ahead: a longer extrapolation of a circle's chord
// leaves the sheet), the pose half way, and the newest pose itself (the
// sheet may have stopped). One pose (a resume): just that pose. None:
// nothing. Poses of older or repeated seqs, and non-finite ones, are
// ignored. Pure code: no clock.
#include <array>
#include <cstdint>
#include <vector>

#include "geometry/quad.h"

namespace stickies {

class SurfacePrediction {
 public:
  static constexpr int kHistory = 8;
  static constexpr int64_t kWindow = 24;

  void reset() { count_ = 0; }
  /// Frame `seq` was tracked (or found) at `surface`.
  void tracked(int64_t seq, const Quad& surface);
  /// The starts for frame `seq`, best guess first.
  std::vector<Quad> starts(int64_t seq, int64_t max_frames = 80) const;
  /// True when starts() extrapolates (two poses within the window).
  bool hasVelocity() const;
  int poses() const { return count_; }

 private:
  struct Pose {
    int64_t seq = -1;
    Quad q{};
  };
  const Pose& newest() const;
  const Pose* oldestInWindow() const;
  std::array<Pose, kHistory> ring_{};
  int next_ = 0, count_ = 0;
};

}  // namespace stickies

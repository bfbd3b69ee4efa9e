#pragma once
// What the surface tracker's next frame starts from: the surface pose it
// last tracked and the newest fiducial pose it was told of (both camera px),
// chained from an initialisation, a re-acquisition or a resume on. The
// service (services/surface_tracker/surface_tracker_logic.h) and the offline
// replay (services/tools/replay) chain the same way.
//   - start(): both poses at the detected corners (the fiducial is drawn
//     there); a resume may give the fiducial its own pose;
//   - tracked(): the surface pose of a tracked frame;
//   - fiducial(): a fiducial pose is taken when it is of a newer frame than
//     the one held and finite (older or repeated seqs are ignored);
//   - waitsForFiducial(): frame `seq` follows a frame this chain tracked
//     whose fiducial has not come yet (lock-step runs wait for it, so that
//     they are deterministic).
#include <cstdint>

#include "geometry/quad.h"

namespace stickies {

class SurfaceChain {
 public:
  /// (Re)started at frame `seq` with the fiducial drawn onto `surface`.
  void start(int64_t seq, const Quad& surface) { start(seq, surface, surface); }
  /// Resumed: the fiducial pose of frame `fiducial_seq`.
  void start(int64_t fiducial_seq, const Quad& surface, const Quad& fiducial) {
    surface_ = surface;
    fiducial_ = fiducial;
    fiducial_seq_ = fiducial_seq;
    tracked_seq_ = -1;
  }
  /// Frame `seq` was tracked at `surface` (the caller checked it is finite).
  void tracked(int64_t seq, const Quad& surface) {
    surface_ = surface;
    tracked_seq_ = seq;
  }
  /// The fiducial of frame `seq` was tracked at `corners`; false when ignored.
  bool fiducial(int64_t seq, const Quad& corners) {
    if (seq <= fiducial_seq_ || !stickies::allFinite(corners)) return false;
    fiducial_ = corners;
    fiducial_seq_ = seq;
    return true;
  }
  bool waitsForFiducial(int64_t seq) const { return tracked_seq_ == seq - 1 && fiducial_seq_ < seq - 1; }

  const Quad& surface() const { return surface_; }
  const Quad& fiducialPose() const { return fiducial_; }
  int64_t trackedSeq() const { return tracked_seq_; }
  int64_t fiducialSeq() const { return fiducial_seq_; }

 private:
  Quad surface_{}, fiducial_{};
  int64_t tracked_seq_ = -1, fiducial_seq_ = -1;
};

}  // namespace stickies

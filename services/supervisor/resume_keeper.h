#pragma once
// Keeps what a restarted tracker or controller needs to resume without a new
// initialisation: the last STICKIES_TEMPLATES and the last tracked poses
// (surface from STICKIES_SURFACE, fiducial and where it was drawn from
// STICKIES_FIDUCIAL). When a child restarts and its first heartbeat shows it
// is listening, republish() sends the templates again with resume = true and
// those poses. Peers that already hold these templates ignore the message
// (same id). Templates older than a pose's templates id are not mixed with it.
#include <optional>

#include "stickies/fiducial_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/templates_t.hpp"
#include "support/lcm_node.h"
#include "support/stamped_publisher.h"
#include "util/channels.h"

namespace stickies::supervisor {

class ResumeKeeper {
 public:
  ResumeKeeper(support::LcmEndpoint& lcm, const Channels& ch);
  /// The supervisor's subscriptions feed these (STICKIES_TEMPLATES and
  /// STICKIES_FIDUCIAL are shared with the re-init driver).
  void onTemplates(const templates_t& m);
  void onFiducial(const fiducial_t& m);
  /// Republishes the templates with the last poses; false when there is
  /// nothing to resume from (no templates, or no pose tracked with them).
  bool republish();
  int64_t republished() const { return out_.progress(); }

 private:
  support::LcmEndpoint& lcm_;
  Channels ch_;
  std::optional<templates_t> templates_;
  struct Pose {
    int64_t seq = -1, templates_id = -1;
    double corners[4][2] = {};
    double projector[4][2] = {};
  };
  Pose surface_, fiducial_;
  support::StampedPublisher<templates_t> out_;  ///< the republications on STICKIES_TEMPLATES
};

}  // namespace stickies::supervisor

#include "resume_keeper.h"

#include <cstring>

#include <spdlog/spdlog.h>

namespace stickies::supervisor {

ResumeKeeper::ResumeKeeper(support::LcmEndpoint& lcm, const Channels& ch)
    : lcm_(lcm), ch_(ch), out_(lcm, ch.templates) {
  lcm_.subscribe<surface_t>(ch_.surface, [this](const surface_t& m, int64_t) {
    if (m.status != surface_t::STATUS_TRACKED || m.seq < surface_.seq) return;
    surface_.seq = m.seq;
    surface_.templates_id = m.templates_id;
    std::memcpy(surface_.corners, m.corners, sizeof surface_.corners);
  });
}

void ResumeKeeper::onTemplates(const templates_t& m) {
  if (m.resume) return;  // our own (or another supervisor's) republication
  templates_ = m;
}

void ResumeKeeper::onFiducial(const fiducial_t& m) {
  if (m.status != fiducial_t::STATUS_TRACKED || m.seq < fiducial_.seq) return;
  fiducial_.seq = m.seq;
  fiducial_.templates_id = m.templates_id;
  std::memcpy(fiducial_.corners, m.corners, sizeof fiducial_.corners);
  std::memcpy(fiducial_.projector, m.projector_corners, sizeof fiducial_.projector);
}

bool ResumeKeeper::republish() {
  if (!templates_ || surface_.templates_id != templates_->id || fiducial_.templates_id != templates_->id) {
    spdlog::info("supervisor: nothing to resume from (no poses tracked with the last templates)");
    return false;
  }
  templates_t t = *templates_;
  t.resume = true;
  t.resume_seq = std::min(surface_.seq, fiducial_.seq);
  std::memcpy(t.resume_surface_corners, surface_.corners, sizeof t.resume_surface_corners);
  std::memcpy(t.resume_fiducial_corners, fiducial_.corners, sizeof t.resume_fiducial_corners);
  std::memcpy(t.resume_projector_corners, fiducial_.projector, sizeof t.resume_projector_corners);
  out_.publish(t, t.resume_seq);
  spdlog::info("supervisor: templates {} republished with the poses of frame {} (resume)", t.id, t.resume_seq);
  return true;
}

}  // namespace stickies::supervisor

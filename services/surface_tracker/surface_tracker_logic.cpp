#include "surface_tracker_logic.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <spdlog/spdlog.h>

#include "support/convert.h"
#include "support/projector_geometry.h"
#include "support/templates_msg.h"
#include "support/tracker_config.h"
#include "util/loop_mode.h"
#include "util/pgm.h"

namespace stickies::surface_tracker {

SurfaceTrackerConfig parseSurfaceTrackerConfig(const Config& root) {
  SurfaceTrackerConfig c;
  const bool lockstep = parseLoopMode(root) == LoopMode::kLockstep;
  const Config s = root.sectionOr("surface_tracker");
  c.wait_fiducial_ms = s.get<double>("wait_fiducial_ms", lockstep ? 1000.0 : 2.0);
  if (!(c.wait_fiducial_ms >= 0)) throw ConfigError(s.where("wait_fiducial_ms") + ": must be >= 0");
  c.roi_margin_px = support::parseRoiMargin(root, "surface_tracker");
  c.reacquire_fresh_ms = s.get<double>("reacquire_fresh_ms", lockstep ? 0.0 : 8.0);
  if (!(c.reacquire_fresh_ms >= 0)) throw ConfigError(s.where("reacquire_fresh_ms") + ": must be >= 0");
  c.reacquire_near_levels = s.get<int>("reacquire_near_levels", c.reacquire_near_levels);
  if (c.reacquire_near_levels < 0 || c.reacquire_near_levels > 6)
    throw ConfigError(s.where("reacquire_near_levels") + ": must be in [0, 6]");
  c.save_init_dir = s.get<std::string>("save_init_dir", "");
  const support::ProjectorGeometry g = support::parseProjectorGeometry(root);
  c.projector_width = g.width_px;
  c.projector_height = g.height_px;
  c.tracking = parseTrackingConfig(root.sectionOr("tracking"));
  return c;
}

SurfaceTrackerLogic::SurfaceTrackerLogic(const SurfaceTrackerConfig& config, SurfaceTrackerOutput& out,
                                         int64_t templates_id_base, int64_t (*stopwatch_us)())
    : cfg_(config),
      out_(out),
      stopwatch_us_(stopwatch_us),
      inbox_(config.max_width, config.max_height),
      roi_(config.max_width, config.max_height),
      tracker_(config.tracking.surface),
      lock_(config.tracking.lock),
      templates_id_base_(templates_id_base) {
  near_cfg_.levels = config.reacquire_near_levels;
}

double SurfaceTrackerLogic::elapsedMs(int64_t since_us) const { return (stopwatch() - since_us) / 1000.0; }

void SurfaceTrackerLogic::onFrame(const frame_t& m, int64_t receive_utime, const Now& now) {
  now_ = now;
  if (!inbox_.add(m, receive_utime)) {
    answer(m.seq, m.exposure_utime, surface_t::STATUS_FRAME_DROPPED, "malformed or unreadable frame");
    return;
  }
  if (pending_ >= 0) processTracking(pending_);  // a newer frame came: do not wait any longer
  const support::FrameMeta& f = *inbox_.find(m.seq);
  if (!initialised_) {
    handleInitFrame(f);
    return;
  }
  if (!support::isFiducialPattern(f.pattern)) {
    answer(f.seq, f.exposure_utime, surface_t::STATUS_SKIPPED, "not a fiducial frame");
    return;
  }
  if (f.projector_cmd_seq >= 0 && f.projector_cmd_seq < templates_seq_) {
    // The fiducial in this exposure was commanded before these templates (a
    // TRACK on its way when the init frames began shows the old fiducial,
    // far off, and the trackers would lock onto it). Neither good nor bad.
    answer(f.seq, f.exposure_utime, surface_t::STATUS_SKIPPED, "fiducial of a command older than the templates");
    return;
  }
  if (chain_.waitsForFiducial(f.seq) && cfg_.wait_fiducial_ms > 0) {
    pending_ = f.seq;
    pending_deadline_us_ = now.mono_us + static_cast<int64_t>(cfg_.wait_fiducial_ms * 1000.0);
    return;
  }
  processTracking(f.seq);
}

void SurfaceTrackerLogic::onFrameSuperseded(const frame_t& m, const Now& now) {
  now_ = now;
  if (pending_ >= 0 && pending_ < m.seq) processTracking(pending_);
  answer(m.seq, m.exposure_utime, surface_t::STATUS_FRAME_DROPPED, "superseded by a newer frame before it was handled");
}

void SurfaceTrackerLogic::onFiducial(const fiducial_t& m, const Now& now) {
  now_ = now;
  const bool chained = m.status == fiducial_t::STATUS_TRACKED && m.templates_id == templates_id_ &&
                       chain_.fiducial(m.seq, support::toQuad(m.corners));
  if (chained) fiducial_drawn_ = support::toQuad(m.projector_corners);
  if (chained && m.tracking_state == fiducial_t::TRACKING_OK) {
    // The last trusted fiducial, camera and projector: its H_pc places a
    // re-acquired surface's fiducial (computed then, not every frame).
    last_ok_fiducial_cam_ = chain_.fiducialPose();
    last_ok_fiducial_proj_ = support::toQuad(m.projector_corners);
    have_last_ok_fiducial_ = true;
    if (cornerRms(last_ok_fiducial_cam_, support::toQuad(m.surface_corners)) <=
        cfg_.tracking.loss.max_disagreement_px)
      drawn_.trusted(last_ok_fiducial_cam_, last_ok_fiducial_proj_);
  }
  if (pending_ >= 0 && m.seq >= pending_ - 1) processTracking(pending_);
}

void SurfaceTrackerLogic::tick(const Now& now) {
  if (pending_ < 0 || now.mono_us < pending_deadline_us_) return;
  now_ = now;
  ++fiducial_waits_timed_out_;
  processTracking(pending_);  // the fiducial of t-1 did not come: track with what we have
}

void SurfaceTrackerLogic::onMode(const mode_t& m) {
  if (m.mode != mode_t::MODE_INIT) return;
  if (m.request_id >= 0 && m.request_id <= request_id_) return;  // a repeat or an older request
  reacquire_ = m.reacquire && anchor_ref_.has_value();
  spdlog::info("surface_tracker: re-initialisation requested by {} (request {}){}", m.source, m.request_id,
               reacquire_ ? ": re-acquisition first" : "");
  initialised_ = false;
  request_id_ = m.request_id;
  init_next_ = 0;
  pending_ = -1;
  stale_finds_ = 0;
}

void SurfaceTrackerLogic::onTemplates(const templates_t& m) {
  if (!m.resume || initialised_) return;
  std::string why;
  auto t = support::templatesFromMessage(m, &why);
  const Quad surface = support::toQuad(m.resume_surface_corners), fiducial = support::toQuad(m.resume_fiducial_corners);
  if (!t || !support::allFinite(surface) || !support::allFinite(fiducial) || !tracker_.setTemplates(*t)) {
    spdlog::warn("surface_tracker: cannot resume from templates {}: {}", m.id, why.empty() ? "bad poses" : why);
    return;
  }
  templates_id_ = m.id;
  templates_seq_ = m.seq;
  request_id_ = m.request_id;
  initialised_ = true;
  h_pc_templates_ = support::toMat3(m.h_pc);
  have_last_ok_fiducial_ = false;
  drawn_.reset();
  drawn_.setHomography(h_pc_templates_);
  setAnchor(*t);  // the same I+ whether these came from a full initialisation or a re-acquisition
  lock_.reset();
  init_next_ = 0;
  chain_.start(m.resume_seq, surface, fiducial);
  fiducial_drawn_.reset();
  if (const Quad d = support::toQuad(m.resume_projector_corners); support::allFinite(d)) fiducial_drawn_ = d;
  prediction_.reset();
  prediction_.tracked(m.resume_seq, surface);
  spdlog::info("surface_tracker: resumed from templates {} at the poses of frame {}", m.id, m.resume_seq);
}

// ---- initialisation -------------------------------------------------------

void SurfaceTrackerLogic::handleInitFrame(const support::FrameMeta& f) {
  static constexpr int8_t kOrder[4] = {frame_t::PATTERN_WHITE, frame_t::PATTERN_BLACK, frame_t::PATTERN_ARUCO,
                                       frame_t::PATTERN_ARUCO_INV};
  const int idx = f.pattern == kOrder[0] ? 0 : f.pattern == kOrder[1] ? 1 : f.pattern == kOrder[2] ? 2
                                              : f.pattern == kOrder[3] ? 3 : -1;
  if (idx < 0) {
    init_next_ = 0;
    answer(f.seq, f.exposure_utime, surface_t::STATUS_INIT_WAITING, "waiting for init frames");
    return;
  }
  // A set is four consecutive exposures in order; anything else restarts it.
  if (idx == 0) {
    init_next_ = 0;
    init_first_seq_ = f.seq;
  }
  if (idx != init_next_ || f.seq != init_first_seq_ + idx) {
    init_next_ = 0;
    answer(f.seq, f.exposure_utime, surface_t::STATUS_INIT_WAITING, "init set incomplete, waiting for WHITE");
    return;
  }
  cv::Mat px = inbox_.acquire(f.seq);
  cv::Mat* dst[4] = {&init_.white, &init_.black, &init_.aruco, &init_.aruco_inv};
  if (!px.empty()) px.copyTo(*dst[idx]);
  if (px.empty() || !inbox_.release(f.seq)) {
    init_next_ = 0;
    answer(f.seq, f.exposure_utime, surface_t::STATUS_FRAME_DROPPED, "init frame lost");
    return;
  }
  if (idx == 0 && reacquire_ && tryReacquire(f)) return;
  if (idx == 2) std::memcpy(init_rect_, f.projector_corners, sizeof init_rect_);
  init_next_ = idx + 1;
  if (idx < 3) {
    answer(f.seq, f.exposure_utime, surface_t::STATUS_INIT_WAITING, "collecting init frames");
    return;
  }
  init_next_ = 0;
  ++init_attempts_;
  const Quad rect = support::toQuad(init_rect_);
  const int64_t t_init = stopwatch();
  InitResult r = initialise(init_, rect, cfg_.tracking.init);
  const bool set_ok = r.ok() && tracker_.setTemplates(r.templates);
  const double init_ms = elapsedMs(t_init);
  if (!set_ok) {
    const std::string why = r.ok() ? "templates rejected" : std::string(toString(r.failure));
    spdlog::info("surface_tracker: initialisation attempt {} at frame {} failed: {}", init_attempts_, f.seq, why);
    if (!cfg_.save_init_dir.empty() && init_attempts_ <= 3) saveInitFrames(f.seq, r.binary);
    answer(f.seq, f.exposure_utime, surface_t::STATUS_INIT_FAILED, why);
    return;
  }
  ++inits_;
  templates_id_ = templates_id_base_ + inits_;
  templates_seq_ = f.seq;
  publishTemplates(f.seq, r, rect);
  h_pc_templates_ = r.H_pc;
  have_last_ok_fiducial_ = false;
  drawn_.reset();
  drawn_.setHomography(h_pc_templates_);
  setAnchor(r.templates);
  lock_.reset();
  initialised_ = true;
  chain_.start(f.seq, r.surface_corners);  // the fiducial will be drawn at the rectangle = these corners
  fiducial_drawn_ = rect;
  prediction_.reset();
  prediction_.tracked(f.seq, r.surface_corners);
  spdlog::info("surface_tracker: initialised at frame {} after {} attempt(s) (templates {}; initialiser {:.1f} ms; "
               "edges {}; the sheet moved {:.2f} px from WHITE to ARUCO, {:.2f} px off a steady motion)",
               f.seq, init_attempts_, templates_id_, init_ms, r.edges_refined ? "refined" : "not refined",
               r.motion.motion_px, r.motion.inconsistency_px);
  init_attempts_ = 0;
  support::fromQuad(r.surface_corners, msg_.corners);
  answer(f.seq, f.exposure_utime, surface_t::STATUS_INIT_OK, "");
}

void SurfaceTrackerLogic::setAnchor(const TrackingTemplates& t) {
  // What a later re-acquisition looks for: the surface of these templates
  // (those of the last full initialisation; a restarted tracker gets them
  // back with the resume).
  anchor_templates_ = t;
  anchor_ref_ = makeReacquireReference(t, rcfg_);
  if (!anchor_ref_) spdlog::warn("surface_tracker: too few features on the surface: no re-acquisition after a loss");
}

bool SurfaceTrackerLogic::tryReacquire(const support::FrameMeta& f) {
  const int64_t t0 = stopwatch();
  // Near the prediction first (a few ms, so the pose is still fresh when
  // tracking goes on from it); the whole frame when that finds nothing.
  ReacquireResult r;
  if (near_cfg_.levels > 0) r = reacquireNear(anchor_templates_, init_.white, prediction_.starts(f.seq), near_cfg_);
  const bool near = r.ok();
  if (!near) r = reacquire(*anchor_ref_, anchor_templates_, init_.white, rcfg_);
  const double ms = elapsedMs(t0);
  Mat3 h_pc = h_pc_templates_;
  if (have_last_ok_fiducial_)
    if (const auto h = homographyFrom4(last_ok_fiducial_cam_, last_ok_fiducial_proj_); h && isUsableHomography(*h))
      h_pc = *h;
  const Quad rect = applyH(h_pc, r.corners);
  QuadLimits lim;
  lim.image_width = cfg_.projector_width;
  lim.image_height = cfg_.projector_height;
  if (!r.ok() || checkQuad(rect, lim) != QuadStatus::kOk) {
    ++reacquire_misses_;
    if (reacquire_misses_ <= 10 || reacquire_misses_ % 100 == 0)
      spdlog::info("surface_tracker: re-acquisition at frame {} failed: {}{} ({} matches, {} inliers, ncc {:.2f}; "
                   "{:.1f} ms)", f.seq, toString(r.failure), r.ok() ? " (the fiducial would leave the projector)" : "",
                   r.matches, r.inliers, r.ncc, ms);
    return false;
  }
  // The poses found in this request (a first find forgets those from before
  // the loss: the gap is a jump, not a speed) start the next search.
  if (stale_finds_ == 0) prediction_.reset();
  prediction_.tracked(f.seq, r.corners);
  // How old the find is once made: the frame's age when handled (it may
  // have queued behind a long search) plus this search.
  const double age_ms =
      ms + (f.exposure_utime > 0 && now_.utime > f.exposure_utime ? (now_.utime - f.exposure_utime) / 1000.0 : 0.0);
  if (cfg_.reacquire_fresh_ms > 0 && age_ms > cfg_.reacquire_fresh_ms && stale_finds_ < kMaxStaleFinds) {
    ++stale_finds_;
    ++stale_finds_total_;
    spdlog::info("surface_tracker: found at frame {} {} but {:.1f} ms old ({:.1f} ms searching): searching the "
                 "next WHITE frame near it", f.seq, near ? "near the prediction" : "by the global search", age_ms, ms);
    // The sheet is there: no full initialisation on this cycle's other frames.
    init_next_ = 0;
    answer(f.seq, f.exposure_utime, surface_t::STATUS_INIT_WAITING, "re-acquisition found a stale pose");
    return true;
  }
  if (!tracker_.setTemplates(anchor_templates_)) return false;  // cannot happen for templates that were received
  templates_t t{};
  t.id = templates_id_base_ + inits_ + 1;
  t.seq = f.seq;
  t.request_id = request_id_;
  t.reacquired = true;
  TrackingTemplates sent = anchor_templates_;
  sent.surface_corners = r.corners;
  support::fromQuad(rect, t.projector_rect);
  support::fromMat3(h_pc, t.h_pc);
  if (!support::templatesToMessage(sent, t)) return false;  // cannot happen for templates that were received
  ++reacquired_;
  reacquired_near_ += near;
  ++inits_;
  templates_id_ = t.id;
  templates_seq_ = f.seq;
  out_.templates(t);
  drawn_.reset();
  drawn_.setHomography(h_pc);
  lock_.reset();
  initialised_ = true;
  reacquire_ = false;
  init_next_ = 0;
  chain_.start(f.seq, r.corners);  // the fiducial is drawn onto these corners
  fiducial_drawn_ = rect;
  stale_finds_ = 0;
  init_attempts_ = 0;
  spdlog::info("surface_tracker: re-acquired at frame {} {} (templates {}; {} inliers, ncc {:.2f}, {:.1f} ms, "
               "{:.1f} ms old)", f.seq, near ? "near the prediction" : "by the global search", templates_id_, r.inliers,
               r.ncc, ms, age_ms);
  support::fromQuad(r.corners, msg_.corners);
  answer(f.seq, f.exposure_utime, surface_t::STATUS_INIT_OK, "re-acquired");
  return true;
}

void SurfaceTrackerLogic::saveInitFrames(int64_t seq, const cv::Mat& binary) const {
  const std::string base = cfg_.save_init_dir + "/init_" + std::to_string(seq) + "_";
  // PGM, not PNG: imgcodecs would add ~120 shared libraries to this
  // process's start-up (docs/startup.md). A dump that fails is said, not fatal.
  try {
    writePgm(base + "white.pgm", init_.white);
    writePgm(base + "black.pgm", init_.black);
    writePgm(base + "aruco.pgm", init_.aruco);
    writePgm(base + "aruco_inv.pgm", init_.aruco_inv);
    if (!binary.empty()) writePgm(base + "binary.pgm", binary);
  } catch (const std::exception& e) {
    spdlog::warn("surface_tracker: save_init_dir: {}", e.what());
  }
}

void SurfaceTrackerLogic::publishTemplates(int64_t seq, const InitResult& r, const Quad& rect) {
  templates_t t{};  // zeroed: the resume fields stay false
  t.id = templates_id_;
  t.seq = seq;
  t.request_id = request_id_;
  support::fromQuad(rect, t.projector_rect);
  support::fromQuad(r.surface_corners, t.surface_corners);
  support::fromMat3(r.H_pc, t.h_pc);
  if (!support::templatesToMessage(r.templates, t)) {
    spdlog::error("surface_tracker: templates of frame {} could not be encoded", seq);
    return;
  }
  out_.templates(t);
}

// ---- tracking ---------------------------------------------------------------

void SurfaceTrackerLogic::processTracking(int64_t seq) {
  pending_ = -1;
  const support::FrameMeta* f = inbox_.find(seq);
  if (!f) return;
  cv::Mat px = inbox_.acquire(seq);
  if (px.empty()) {
    answer(seq, f->exposure_utime, surface_t::STATUS_FRAME_DROPPED, "frame overwritten before it was read");
    return;
  }
  // The first frame after a re-acquisition that searched several WHITE
  // frames, or after frames that never came (a stalled capture), starts
  // where the sheet's speed since then puts it.
  Quad surface_prev = chain_.surface();
  if ((chain_.trackedSeq() < 0 || seq - chain_.trackedSeq() > kGapFrames) && prediction_.hasVelocity())
    surface_prev = prediction_.starts(seq).front();
  // The fiducial where this frame drew it, when that is somewhere new.
  const Quad fiducial_prev = drawn_.start(support::toQuad(f->projector_corners), chain_.fiducialPose(), fiducial_drawn_);
  const bool roi_ok = roi_.build(px, {&surface_prev, &fiducial_prev}, cfg_.roi_margin_px);
  const bool intact = inbox_.release(seq);
  if (!intact) {
    answer(seq, f->exposure_utime, surface_t::STATUS_FRAME_DROPPED, "frame torn while read");
    return;
  }
  if (!roi_ok) {
    answer(seq, f->exposure_utime, surface_t::STATUS_FAILED, "quad outside the image");
    return;
  }
  if (!inbox_.covers(seq, roi_.x0(), roi_.y0(), roi_.width(), roi_.height())) {
    answer(seq, f->exposure_utime, surface_t::STATUS_FRAME_DROPPED, support::kOutsideCropDetail);
    return;
  }
  const esm::Result r = tracker_.track(roi_, support::polarityOf(f->pattern), surface_prev, fiducial_prev);
  msg_.iterations = static_cast<int16_t>(r.iterations);
  msg_.residual = static_cast<float>(r.residual_rms);
  msg_.gain = static_cast<float>(r.gain);
  msg_.converged = r.status == esm::Status::kConverged;
  if (!r.ok() || !support::allFinite(r.corners)) {
    answer(seq, f->exposure_utime, surface_t::STATUS_FAILED, "ESM diverged");
    return;
  }
  // ESM can "converge" to a folded or collapsed quad on a frame without
  // texture (all black): that is not a pose of the sheet, and chained it
  // would seed the next frame with garbage.
  if (const QuadStatus q = checkQuad(r.corners); q != QuadStatus::kOk) {
    answer(seq, f->exposure_utime, surface_t::STATUS_FAILED, "ESM gave an unusable quad: " + std::string(toString(q)));
    return;
  }
  // A converged lock on other sheet points than the template's is a loss:
  // untracked answers until new templates (tracking/lock_check.h).
  const LockVerdict before = lock_.verdict();
  if (const double ncc = tracker_.lastNcc(); std::isfinite(ncc)) {
    min_ncc_ = std::min(min_ncc_, ncc);
    doubtful_frames_ += ncc < cfg_.tracking.lock.min_ncc;
  }
  if (lock_.update(tracker_.lastNcc()) == LockVerdict::kWrong) {
    if (before != LockVerdict::kWrong) {
      ++wrong_locks_;
      spdlog::warn("surface_tracker: wrong lock at frame {}: the tracked patch does not look like the template "
                   "(ncc {:.2f} for {} frames)", seq, tracker_.lastNcc(), cfg_.tracking.lock.frames);
    }
    answer(seq, f->exposure_utime, surface_t::STATUS_FAILED, "wrong lock (the patch does not match the template)");
    return;
  }
  chain_.tracked(seq, r.corners);
  prediction_.tracked(seq, r.corners);
  support::fromQuad(r.corners, msg_.corners);
  answer(seq, f->exposure_utime, surface_t::STATUS_TRACKED, "");
}

void SurfaceTrackerLogic::answer(int64_t seq, int64_t exposure_utime, int8_t status, const std::string& detail) {
  msg_.seq = seq;
  msg_.exposure_utime = exposure_utime;
  msg_.input_utime = now_.utime;
  msg_.templates_id = initialised_ || status == surface_t::STATUS_INIT_OK ? templates_id_ : -1;
  msg_.status = status;
  msg_.detail = detail;
  if (status != surface_t::STATUS_TRACKED && status != surface_t::STATUS_INIT_OK) {
    msg_.iterations = 0;
    msg_.converged = false;
  }
  out_.surface(msg_);
  ++progress_;
  last_seq_ = seq;
  // A wrong lock is LOST at once (the supervisor re-acquires from the next
  // fiducial answer, not after lost_after_frames untracked ones).
  const bool wrong = initialised_ && lock_.verdict() == LockVerdict::kWrong;
  const int8_t state = !initialised_ ? tracking_status_t::STATE_INIT
                       : wrong       ? tracking_status_t::STATE_LOST
                                     : tracking_status_t::STATE_TRACKING;
  if (state != status_.state) status_changed_ = true;
  status_.state = state;
  status_.reason = status == surface_t::STATUS_INIT_FAILED ? detail : wrong ? std::string("wrong lock") : std::string();
}

tracking_status_t SurfaceTrackerLogic::status() const {
  tracking_status_t s = status_;
  s.seq = last_seq_;
  s.templates_id = initialised_ ? templates_id_ : -1;
  s.init_attempts = init_attempts_;
  return s;
}

bool SurfaceTrackerLogic::takeStatusChange() {
  const bool changed = status_changed_;
  status_changed_ = false;
  return changed;
}

}  // namespace stickies::surface_tracker

// stickies-surface-tracker: initialisation and surface tracking (DESIGN
// sec. 5). Answers every STICKIES_FRAME with one STICKIES_SURFACE.
//
// INIT: collects four consecutive init exposures (WHITE, BLACK, ARUCO,
// ARUCO_INV, in that order, consecutive seqs) and runs the initialiser on
// them, with the rectangle the projector reports it showed them at. Failure:
// the next four frames are tried (the projector keeps cycling). Success:
// STICKIES_TEMPLATES, then STATUS_INIT_OK with the surface corners.
// TRACKING: ESM on the F / ~F frames with the pixel mask placed at the
// fiducial pose of the previous frame (STICKIES_FIDUCIAL); when this tracker
// tracked frame t-1 it waits for the fiducial pose of t-1 before tracking t
// (up to surface_tracker.wait_fiducial_ms), so that lock-step runs are
// deterministic. Other frames are answered STATUS_SKIPPED.
// STICKIES_MODE with MODE_INIT starts a new initialisation.
// RE-ACQUISITION (mode_t.reacquire, after a loss): each WHITE init frame is
// first searched for the surface of the last full initialisation
// (tracking/reacquire.h). Found: STICKIES_TEMPLATES with those templates
// (reacquired = true) at the found corners, the fiducial to be drawn there
// through the last tracked H_pc, and tracking goes on from the next
// fiducial frame: the same sheet points, and the init frames cut short
// after their first (WHITE) frame. Not found: the four frames as above.
// RESUME: after a restart, templates republished by the supervisor (resume
// = true) with the last poses make it track again at once, without init
// frames (services/supervisor/resume_keeper.h).
#include <optional>

#include <opencv2/core.hpp>

#include <spdlog/spdlog.h>

#include "stickies/fiducial_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/templates_t.hpp"
#include "stickies/tracking_status_t.hpp"
#include "support/clock.h"
#include "support/convert.h"
#include "support/frame_inbox.h"
#include "support/lcm_node.h"
#include "support/projector_geometry.h"
#include "support/service_main.h"
#include "support/templates_msg.h"
#include "support/tracker_config.h"
#include "tracking/frame_roi.h"
#include "tracking/initialiser.h"
#include "tracking/reacquire.h"
#include "tracking/surface_tracker.h"
#include "tracking/tracking_config.h"
#include "util/pgm.h"
#include "util/loop_mode.h"

namespace stickies {
namespace {

struct SurfaceServiceConfig {
  double wait_fiducial_ms = 1000.0;
  int roi_margin_px = 24;
  std::string save_init_dir;  ///< write the init frames of failed attempts here (PGM), "" = off
  int max_width = 1280, max_height = 1024;
  double projector_width = 1024, projector_height = 768;  ///< a re-acquired fiducial must be drawn inside
};

SurfaceServiceConfig parseServiceConfig(const Config& root) {
  SurfaceServiceConfig c;
  const bool lockstep = parseLoopMode(root) == LoopMode::kLockstep;
  const Config s = root.sectionOr("surface_tracker");
  c.wait_fiducial_ms = s.get<double>("wait_fiducial_ms", lockstep ? 1000.0 : 2.0);
  if (!(c.wait_fiducial_ms >= 0)) throw ConfigError(s.where("wait_fiducial_ms") + ": must be >= 0");
  c.roi_margin_px = svc::parseRoiMargin(root, "surface_tracker");
  c.save_init_dir = s.get<std::string>("save_init_dir", "");
  const svc::ProjectorGeometry g = svc::parseProjectorGeometry(root);
  c.projector_width = g.width_px;
  c.projector_height = g.height_px;
  return c;
}

class SurfaceService {
 public:
  explicit SurfaceService(const svc::ServiceContext& ctx)
      : ctx_(ctx),
        cfg_(parseServiceConfig(ctx.root)),
        tcfg_(parseTrackingConfig(ctx.root.sectionOr("tracking"))),
        ch_(parseChannels(ctx.root)),
        lcm_(svc::parseLcmUrls(ctx.root).control),
        heartbeat_(lcm_, ch_.heartbeat, ctx.name),
        inbox_(cfg_.max_width, cfg_.max_height),
        roi_(cfg_.max_width, cfg_.max_height),
        tracker_(tcfg_.surface) {
    templates_id_base_ = svc::nowUtime() * 1000;
    // OpenCV's thread pool (the initialiser's blur and ArUco detection) on a
    // 2-core machine shared with the whole loop: workers wake late and fight
    // the other services. surface_tracker.opencv_threads (default 1).
    const int threads = ctx.root.sectionOr("surface_tracker").get<int>("opencv_threads", 1);
    if (threads < 0) throw ConfigError(ctx.root.sectionOr("surface_tracker").where("opencv_threads") + ": must be >= 0");
    cv::setNumThreads(threads);
    lcm_.subscribe<frame_t>(ch_.frame, [this](const frame_t& m, int64_t rt) { onFrame(m, rt); });
    lcm_.subscribe<fiducial_t>(ch_.fiducial, [this](const fiducial_t& m, int64_t) { onFiducial(m); });
    lcm_.subscribe<mode_t>(ch_.mode, [this](const mode_t& m, int64_t) { onMode(m); });
    lcm_.subscribe<templates_t>(ch_.templates, [this](const templates_t& m, int64_t) { onResume(m); });
  }

  int run() {
    spdlog::info("surface_tracker: waiting for init frames on {}", ch_.frame);
    while (!ctx_.stopRequested()) {
      lcm_.handle(pending_ >= 0 ? 1 : 20);
      if (pending_ >= 0 && svc::monoUs() >= pending_deadline_us_) {
        ++fiducial_waits_timed_out_;
        processTracking(pending_);  // the fiducial of t-1 did not come: track with what we have
      }
      heartbeat_.tick(progress_, last_seq_);
      publishStatusIfDue();
    }
    spdlog::info("surface_tracker: {} frames, {} initialisations ({} of them re-acquisitions, {} WHITE frames searched "
                 "in vain), {} fiducial waits timed out, {} frames dropped", progress_, inits_, reacquired_,
                 reacquire_misses_, fiducial_waits_timed_out_, inbox_.dropped());
    return 0;
  }

 private:
  void onFrame(const frame_t& m, int64_t recv) {
    if (!inbox_.add(m, recv)) {
      publishStatus(m.seq, m.exposure_utime, surface_t::STATUS_FRAME_DROPPED, "malformed or unreadable frame");
      return;
    }
    if (pending_ >= 0) processTracking(pending_);  // a newer frame came: do not wait any longer
    const svc::FrameMeta& f = *inbox_.find(m.seq);
    if (!initialised_) {
      handleInitFrame(f);
      return;
    }
    if (!svc::isFiducialPattern(f.pattern)) {
      publishStatus(f.seq, f.exposure_utime, surface_t::STATUS_SKIPPED, "not a fiducial frame");
      return;
    }
    if (f.projector_cmd_seq >= 0 && f.projector_cmd_seq < templates_seq_) {
      // The fiducial in this exposure was commanded before these templates
      // (measured after a re-acquisition: a TRACK already on its way when
      // the init frames began showed the old fiducial, 80 px off, and the
      // trackers locked onto it). Neither good nor bad.
      publishStatus(f.seq, f.exposure_utime, surface_t::STATUS_SKIPPED, "fiducial of a command older than the templates");
      return;
    }
    if (tracked_seq_ == f.seq - 1 && fiducial_seq_ < f.seq - 1 && cfg_.wait_fiducial_ms > 0) {
      pending_ = f.seq;
      pending_deadline_us_ = svc::monoUs() + static_cast<int64_t>(cfg_.wait_fiducial_ms * 1000.0);
      return;
    }
    processTracking(f.seq);
  }

  void onFiducial(const fiducial_t& m) {
    if (m.status == fiducial_t::STATUS_TRACKED && m.seq > fiducial_seq_ && m.templates_id == templates_id_) {
      const Quad q = svc::toQuad(m.corners);
      if (svc::allFinite(q)) {
        fiducial_prev_ = q;
        fiducial_seq_ = m.seq;
        // The last trusted fiducial, camera and projector: its H_pc places a
        // re-acquired surface's fiducial (computed then, not every frame).
        if (m.tracking_state == fiducial_t::TRACKING_OK) {
          last_ok_fiducial_cam_ = q;
          last_ok_fiducial_proj_ = svc::toQuad(m.projector_corners);
          have_last_ok_fiducial_ = true;
        }
      }
    }
    if (pending_ >= 0 && m.seq >= pending_ - 1) processTracking(pending_);
  }

  void onMode(const mode_t& m) {
    if (m.mode != mode_t::MODE_INIT) return;
    if (m.request_id >= 0 && m.request_id <= request_id_) return;  // a repeat or an older request
    reacquire_ = m.reacquire && anchor_ref_.has_value();
    spdlog::info("surface_tracker: re-initialisation requested by {} (request {}){}", m.source, m.request_id,
                 reacquire_ ? ": re-acquisition first" : "");
    initialised_ = false;
    request_id_ = m.request_id;
    init_next_ = 0;
    pending_ = -1;
  }

  void onResume(const templates_t& m) {
    if (!m.resume || initialised_) return;
    std::string why;
    auto t = svc::templatesFromMessage(m, &why);
    const Quad surface = svc::toQuad(m.resume_surface_corners), fiducial = svc::toQuad(m.resume_fiducial_corners);
    if (!t || !svc::allFinite(surface) || !svc::allFinite(fiducial) || !tracker_.setTemplates(*t)) {
      spdlog::warn("surface_tracker: cannot resume from templates {}: {}", m.id, why.empty() ? "bad poses" : why);
      return;
    }
    templates_id_ = m.id;
    templates_seq_ = m.seq;
    request_id_ = m.request_id;
    initialised_ = true;
    h_pc_templates_ = svc::toMat3(m.h_pc);
    have_last_ok_fiducial_ = false;
    setAnchor(*t);  // the same I+ whether these came from a full initialisation or a re-acquisition
    init_next_ = 0;
    surface_prev_ = surface;
    fiducial_prev_ = fiducial;
    fiducial_seq_ = m.resume_seq;
    tracked_seq_ = -1;
    spdlog::info("surface_tracker: resumed from templates {} at the poses of frame {}", m.id, m.resume_seq);
  }

  // ---- initialisation -------------------------------------------------
  void handleInitFrame(const svc::FrameMeta& f) {
    static constexpr int8_t kOrder[4] = {frame_t::PATTERN_WHITE, frame_t::PATTERN_BLACK, frame_t::PATTERN_ARUCO,
                                         frame_t::PATTERN_ARUCO_INV};
    input_utime_ = svc::nowUtime();
    const int idx = f.pattern == kOrder[0] ? 0 : f.pattern == kOrder[1] ? 1 : f.pattern == kOrder[2] ? 2
                                                : f.pattern == kOrder[3] ? 3 : -1;
    if (idx < 0) {
      init_next_ = 0;
      publishStatus(f.seq, f.exposure_utime, surface_t::STATUS_INIT_WAITING, "waiting for init frames");
      return;
    }
    // A set is four consecutive exposures in order; anything else restarts it.
    if (idx == 0) {
      init_next_ = 0;
      init_first_seq_ = f.seq;
    }
    if (idx != init_next_ || f.seq != init_first_seq_ + idx) {
      init_next_ = 0;
      publishStatus(f.seq, f.exposure_utime, surface_t::STATUS_INIT_WAITING, "init set incomplete, waiting for WHITE");
      return;
    }
    cv::Mat px = inbox_.acquire(f.seq);
    cv::Mat* dst[4] = {&init_.white, &init_.black, &init_.aruco, &init_.aruco_inv};
    if (!px.empty()) px.copyTo(*dst[idx]);
    if (px.empty() || !inbox_.release(f.seq)) {
      init_next_ = 0;
      publishStatus(f.seq, f.exposure_utime, surface_t::STATUS_FRAME_DROPPED, "init frame lost");
      return;
    }
    if (idx == 0 && reacquire_ && tryReacquire(f)) return;
    if (idx == 2) std::memcpy(init_rect_, f.projector_corners, sizeof init_rect_);
    init_next_ = idx + 1;
    if (idx < 3) {
      publishStatus(f.seq, f.exposure_utime, surface_t::STATUS_INIT_WAITING, "collecting init frames");
      return;
    }
    init_next_ = 0;
    ++init_attempts_;
    const Quad rect = svc::toQuad(init_rect_);
    const int64_t t_init = svc::monoUs();
    InitResult r = initialise(init_, rect, tcfg_.init);
    const bool set_ok = r.ok() && tracker_.setTemplates(r.templates);
    last_init_ms_ = (svc::monoUs() - t_init) / 1000.0;
    if (!set_ok) {
      const std::string why = r.ok() ? "templates rejected" : std::string(toString(r.failure));
      spdlog::info("surface_tracker: initialisation attempt {} at frame {} failed: {}", init_attempts_, f.seq, why);
      if (!cfg_.save_init_dir.empty() && init_attempts_ <= 3) saveInitFrames(f.seq, r.binary);
      publishStatus(f.seq, f.exposure_utime, surface_t::STATUS_INIT_FAILED, why);
      return;
    }
    ++inits_;
    templates_id_ = templates_id_base_ + inits_;
    templates_seq_ = f.seq;
    publishTemplates(f.seq, r, rect);
    h_pc_templates_ = r.H_pc;
    have_last_ok_fiducial_ = false;
    setAnchor(r.templates);
    initialised_ = true;
    surface_prev_ = r.surface_corners;
    fiducial_prev_ = r.surface_corners;  // the fiducial will be drawn at the rectangle = these corners
    fiducial_seq_ = f.seq;
    tracked_seq_ = -1;
    spdlog::info("surface_tracker: initialised at frame {} after {} attempt(s) (templates {}; initialiser {:.1f} ms)",
                 f.seq, init_attempts_, templates_id_, last_init_ms_);
    init_attempts_ = 0;
    svc::fromQuad(r.surface_corners, msg_.corners);
    publishStatus(f.seq, f.exposure_utime, surface_t::STATUS_INIT_OK, "");
  }

  /// What a later re-acquisition looks for: the surface of these templates
  /// (those of the last full initialisation; a restarted tracker gets them
  /// back with the resume).
  void setAnchor(const TrackingTemplates& t) {
    anchor_templates_ = t;
    anchor_ref_ = makeReacquireReference(t, rcfg_);
    if (!anchor_ref_) spdlog::warn("surface_tracker: too few features on the surface: no re-acquisition after a loss");
  }

  /// Re-acquisition on the WHITE frame `f` (its pixels in init_.white).
  bool tryReacquire(const svc::FrameMeta& f) {
    const int64_t t0 = svc::monoUs();
    const ReacquireResult r = reacquire(*anchor_ref_, anchor_templates_, init_.white, rcfg_);
    const double ms = (svc::monoUs() - t0) / 1000.0;
    Mat3 h_pc = h_pc_templates_;
    if (have_last_ok_fiducial_)
      if (const auto h = homographyFrom4(last_ok_fiducial_cam_, last_ok_fiducial_proj_); h && isUsableHomography(*h))
        h_pc = *h;
    const Quad rect = applyH(h_pc, r.corners);
    QuadLimits lim;
    lim.image_width = cfg_.projector_width;
    lim.image_height = cfg_.projector_height;
    if (!r.ok() || checkQuad(rect, lim) != QuadStatus::kOk || !tracker_.setTemplates(anchor_templates_)) {
      ++reacquire_misses_;
      if (reacquire_misses_ <= 10 || reacquire_misses_ % 100 == 0)
        spdlog::info("surface_tracker: re-acquisition at frame {} failed: {}{} ({} matches, {} inliers, ncc {:.2f}; "
                     "{:.1f} ms)", f.seq, toString(r.failure), r.ok() ? " (the fiducial would leave the projector)" : "",
                     r.matches, r.inliers, r.ncc, ms);
      return false;
    }
    templates_t t{};
    t.id = templates_id_base_ + inits_ + 1;
    t.seq = f.seq;
    t.request_id = request_id_;
    t.reacquired = true;
    TrackingTemplates sent = anchor_templates_;
    sent.surface_corners = r.corners;
    svc::fromQuad(rect, t.projector_rect);
    svc::fromMat3(h_pc, t.h_pc);
    if (!svc::templatesToMessage(sent, t)) return false;  // cannot happen for templates that were received
    ++reacquired_;
    ++inits_;
    templates_id_ = t.id;
    templates_seq_ = f.seq;
    t.publish_utime = svc::nowUtime();
    lcm_.publish(ch_.templates, t);
    initialised_ = true;
    reacquire_ = false;
    init_next_ = 0;
    surface_prev_ = fiducial_prev_ = r.corners;  // the fiducial is drawn onto these corners
    fiducial_seq_ = f.seq;
    tracked_seq_ = -1;
    init_attempts_ = 0;
    spdlog::info("surface_tracker: re-acquired at frame {} (templates {}; {} inliers, ncc {:.2f}, {:.1f} ms)", f.seq,
                 templates_id_, r.inliers, r.ncc, ms);
    svc::fromQuad(r.corners, msg_.corners);
    publishStatus(f.seq, f.exposure_utime, surface_t::STATUS_INIT_OK, "re-acquired");
    return true;
  }

  void saveInitFrames(int64_t seq, const cv::Mat& binary) const {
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

  void publishTemplates(int64_t seq, const InitResult& r, const Quad& rect) {
    templates_t t{};  // zeroed: the resume fields stay false
    t.id = templates_id_;
    t.seq = seq;
    t.publish_utime = svc::nowUtime();
    t.request_id = request_id_;
    svc::fromQuad(rect, t.projector_rect);
    svc::fromQuad(r.surface_corners, t.surface_corners);
    svc::fromMat3(r.H_pc, t.h_pc);
    if (!svc::templatesToMessage(r.templates, t)) {
      spdlog::error("surface_tracker: templates of frame {} could not be encoded", seq);
      return;
    }
    lcm_.publish(ch_.templates, t);
  }

  // ---- tracking -------------------------------------------------------
  void processTracking(int64_t seq) {
    pending_ = -1;
    const svc::FrameMeta* f = inbox_.find(seq);
    if (!f) return;
    input_utime_ = svc::nowUtime();
    cv::Mat px = inbox_.acquire(seq);
    if (px.empty()) {
      publishStatus(seq, f->exposure_utime, surface_t::STATUS_FRAME_DROPPED, "frame overwritten before it was read");
      return;
    }
    const bool roi_ok = roi_.build(px, {&surface_prev_, &fiducial_prev_}, cfg_.roi_margin_px);
    const bool intact = inbox_.release(seq);
    if (!intact) {
      publishStatus(seq, f->exposure_utime, surface_t::STATUS_FRAME_DROPPED, "frame torn while read");
      return;
    }
    if (!roi_ok) {
      publishStatus(seq, f->exposure_utime, surface_t::STATUS_FAILED, "quad outside the image");
      return;
    }
    const esm::Result r = tracker_.track(roi_, svc::polarityOf(f->pattern), surface_prev_, fiducial_prev_);
    msg_.iterations = static_cast<int16_t>(r.iterations);
    msg_.residual = static_cast<float>(r.residual_rms);
    msg_.gain = static_cast<float>(r.gain);
    msg_.converged = r.status == esm::Status::kConverged;
    if (!r.ok() || !svc::allFinite(r.corners)) {
      publishStatus(seq, f->exposure_utime, surface_t::STATUS_FAILED, "ESM diverged");
      return;
    }
    surface_prev_ = r.corners;
    tracked_seq_ = seq;
    svc::fromQuad(r.corners, msg_.corners);
    publishStatus(seq, f->exposure_utime, surface_t::STATUS_TRACKED, "");
  }

  void publishStatus(int64_t seq, int64_t exposure_utime, int8_t status, const char* detail) {
    publishStatus(seq, exposure_utime, status, std::string(detail));
  }
  void publishStatus(int64_t seq, int64_t exposure_utime, int8_t status, const std::string& detail) {
    msg_.seq = seq;
    msg_.exposure_utime = exposure_utime;
    msg_.input_utime = input_utime_ ? input_utime_ : svc::nowUtime();
    msg_.templates_id = initialised_ || status == surface_t::STATUS_INIT_OK ? templates_id_ : -1;
    msg_.status = status;
    msg_.detail = detail;
    if (status != surface_t::STATUS_TRACKED && status != surface_t::STATUS_INIT_OK) {
      msg_.iterations = 0;
      msg_.converged = false;
    }
    msg_.publish_utime = svc::nowUtime();
    lcm_.publish(ch_.surface, msg_);
    input_utime_ = 0;
    ++progress_;
    last_seq_ = seq;
    const int8_t state = initialised_ ? tracking_status_t::STATE_TRACKING : tracking_status_t::STATE_INIT;
    if (state != status_.state) status_due_us_ = 0;
    status_.state = state;
    status_.reason = status == surface_t::STATUS_INIT_FAILED ? detail : std::string();
  }

  void publishStatusIfDue() {
    const int64_t now = svc::monoUs();
    if (now < status_due_us_) return;
    status_due_us_ = now + 500000;
    status_.utime = svc::nowUtime();
    status_.service = ctx_.name;
    status_.seq = last_seq_;
    status_.templates_id = initialised_ ? templates_id_ : -1;
    status_.init_attempts = init_attempts_;
    lcm_.publish(ch_.tracking_status, status_);
  }

  const svc::ServiceContext& ctx_;
  SurfaceServiceConfig cfg_;
  TrackingConfig tcfg_;
  Channels ch_;
  svc::LcmEndpoint lcm_;
  svc::Heartbeat heartbeat_;
  svc::FrameInbox inbox_;
  FrameRoi roi_;
  SurfaceTracker tracker_;
  surface_t msg_{};
  tracking_status_t status_{};
  int64_t status_due_us_ = 0;

  bool initialised_ = false;
  InitFrames init_;
  int init_next_ = 0;
  int64_t init_first_seq_ = -1;
  double init_rect_[4][2] = {};
  int64_t init_attempts_ = 0, inits_ = 0;
  double last_init_ms_ = 0;  ///< wall time of the last initialise() + setTemplates()
  int64_t templates_id_base_ = 0, templates_id_ = -1, request_id_ = -1;
  int64_t templates_seq_ = -1;  ///< the frame the templates in use were made (or found) at

  // Re-acquisition: the last full initialisation's surface, and what gives H_pc.
  ReacquireConfig rcfg_;
  std::optional<ReacquireReference> anchor_ref_;
  TrackingTemplates anchor_templates_;
  Mat3 h_pc_templates_ = Mat3::Identity();  ///< H_pc of the templates in use (init or resume)
  Quad last_ok_fiducial_cam_{}, last_ok_fiducial_proj_{};  ///< the last trusted fiducial of these templates
  bool have_last_ok_fiducial_ = false;
  bool reacquire_ = false;  ///< the current request asks for a re-acquisition first
  int64_t reacquired_ = 0, reacquire_misses_ = 0;

  Quad surface_prev_{}, fiducial_prev_{};
  int64_t tracked_seq_ = -1, fiducial_seq_ = -1;
  int64_t pending_ = -1, pending_deadline_us_ = 0;
  int64_t input_utime_ = 0;
  int64_t progress_ = 0, last_seq_ = -1, fiducial_waits_timed_out_ = 0;
};

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  return stickies::svc::runService("surface_tracker", argc, argv, [](const stickies::svc::ServiceContext& ctx) {
    stickies::SurfaceService s(ctx);
    return s.run();
  });
}

#include "command_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/SVD>

#include "geometry/homography.h"
#include "support/convert.h"

namespace stickies::projector {
namespace {
std::string checkQuadField(const double (&c)[4][2], const CommandLimits& l, const char* what) {
  QuadLimits q;
  q.image_width = l.width_px;
  q.image_height = l.height_px;
  q.margin = l.margin_px;
  q.min_area = l.min_area_px2;
  const Quad quad = support::toQuad(c);
  switch (checkQuad(quad, q)) {
    case QuadStatus::kOk:
      // TL, TR, BR, BL is clockwise in image coordinates; the other order
      // would show the content mirrored.
      return signedArea(quad) > 0 ? std::string() : std::string(what) + " in the wrong order (mirrored)";
    case QuadStatus::kNotFinite: return std::string(what) + " not finite";
    case QuadStatus::kOutsideImage: return std::string(what) + " outside the projector image";
    default: return std::string(what) + " degenerate (too small, not convex or wrong order)";
  }
}

std::string checkGeometry(const projector_cmd_t& cmd, const CommandLimits& l) {
  switch (cmd.mode) {
    case projector_cmd_t::MODE_HOLD:
    case projector_cmd_t::MODE_BLANK: return {};
    case projector_cmd_t::MODE_INIT: return checkQuadField(cmd.init_rect, l, "init rectangle");
    case projector_cmd_t::MODE_TRACK: {
      std::string why = checkQuadField(cmd.fiducial_corners, l, "fiducial corners");
      if (!why.empty()) return why;
      const Mat3 h = support::toMat3(cmd.content_h);
      if (!h.allFinite() || !isUsableHomography(h)) return "content homography not finite or singular";
      // The content homography must put the content's corners on the fiducial corners.
      const Quad want = support::toQuad(cmd.fiducial_corners), unit = unitSquare();
      for (int i = 0; i < 4; ++i)
        if (!((applyH(h, unit[i]) - want[i]).norm() < 0.5)) return "content homography disagrees with the corners";
      return {};
    }
    default: return "unknown mode " + std::to_string(cmd.mode);
  }
}

std::string conditioningWhy(const projector_cmd_t& cmd, const CommandLimits& l, double* cond_out) {
  if (cmd.mode != projector_cmd_t::MODE_TRACK || !(l.max_condition > 0)) return {};
  const double c = contentCondition(cmd);
  if (cond_out) *cond_out = c;
  if (c <= l.max_condition) return {};
  return "content homography ill-conditioned (condition " + std::to_string(c) + " > " +
         std::to_string(l.max_condition) + ")";
}
}  // namespace

double contentCondition(const projector_cmd_t& cmd) {
  const Mat3 h = support::toMat3(cmd.content_h);
  const Quad q = support::toQuad(cmd.fiducial_corners);
  if (!h.allFinite()) return std::numeric_limits<double>::infinity();
  Vec2 c = Vec2::Zero();
  for (int i = 0; i < 4; ++i) c += q[i] / 4.0;
  double r = 0;
  for (int i = 0; i < 4; ++i) r += (q[i] - c).norm() / 4.0;
  if (!(r > 0) || !std::isfinite(r)) return std::numeric_limits<double>::infinity();
  const double s = std::sqrt(2.0) / r;
  Mat3 tp;  // projector px -> centroid 0, mean radius sqrt 2
  tp << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
  Mat3 tu_inv;  // [-1, 1]^2 -> unit square (whose corners have radius sqrt 2 about its centre)
  tu_inv << 0.5, 0, 0.5, 0, 0.5, 0.5, 0, 0, 1;
  const Mat3 n = tp * h * tu_inv;
  const Eigen::JacobiSVD<Mat3> svd(n);
  const auto sv = svd.singularValues();
  if (!(sv(2) > 0)) return std::numeric_limits<double>::infinity();
  return sv(0) / sv(2);
}

std::string checkCommand(const projector_cmd_t& cmd, const CommandLimits& l) {
  std::string why = checkGeometry(cmd, l);
  if (!why.empty()) return why;
  return conditioningWhy(cmd, l, nullptr);
}

const char* rejectName(Reject r) {
  switch (r) {
    case Reject::kGeometry: return "geometry";
    case Reject::kConditioning: return "conditioning";
    case Reject::kSpeed: return "speed";
    case Reject::kRequest: return "request";
    default: return "?";
  }
}

void CommandGate::noteRequest(int64_t request_id) { request_id_ = std::max(request_id_, request_id); }

int64_t CommandGate::rejectedTotal() const {
  int64_t n = 0;
  for (int64_t c : counts_) n += c;
  return n;
}

std::string CommandGate::reject(Reject r, std::string why) {
  ++counts_[static_cast<int>(r)];
  return why;
}

std::string CommandGate::check(const projector_cmd_t& cmd) {
  std::string why = checkGeometry(cmd, limits_);
  if (!why.empty()) return reject(Reject::kGeometry, std::move(why));
  double cond = 0;
  why = conditioningWhy(cmd, limits_, &cond);
  if (!why.empty()) return reject(Reject::kConditioning, std::move(why));
  if (cmd.mode == projector_cmd_t::MODE_INIT) {
    if (request_id_ < 0 || cmd.request_id != request_id_)
      return reject(Reject::kRequest, "mode change without the supervisor's current request id (got " +
                                          std::to_string(cmd.request_id) + ", current " +
                                          std::to_string(request_id_) + ")");
    return {};
  }
  if (cmd.mode != projector_cmd_t::MODE_TRACK) return {};
  const bool answers_request = cmd.request_id >= 0 && cmd.request_id == request_id_;
  if (have_track_ && !answers_request && limits_.max_corner_step_px > 0) {
    int64_t frames = (cmd.seq >= 0 && last_seq_ >= 0) ? cmd.seq - last_seq_ : 1;
    frames = std::clamp<int64_t>(frames, 1, std::max<int64_t>(1, limits_.max_step_frames));
    double step = 0;
    for (int i = 0; i < 4; ++i)
      step = std::max(step, std::hypot(cmd.fiducial_corners[i][0] - last_corners_[i][0],
                                       cmd.fiducial_corners[i][1] - last_corners_[i][1]));
    const double per_frame = step / static_cast<double>(frames);
    if (per_frame > limits_.max_corner_step_px)
      return reject(Reject::kSpeed, "fiducial corner moves " + std::to_string(per_frame) + " px per frame (limit " +
                                        std::to_string(limits_.max_corner_step_px) + ")");
    max_step_seen_ = std::max(max_step_seen_, per_frame);
  }
  max_condition_seen_ = std::max(max_condition_seen_, cond);
  return {};
}

void CommandGate::applied(const projector_cmd_t& cmd) {
  switch (cmd.mode) {
    case projector_cmd_t::MODE_TRACK:
      std::copy(&cmd.fiducial_corners[0][0], &cmd.fiducial_corners[0][0] + 8, &last_corners_[0][0]);
      if (cmd.seq >= 0) last_seq_ = cmd.seq;
      have_track_ = true;
      break;
    case projector_cmd_t::MODE_HOLD: break;
    default: have_track_ = false;  // INIT, BLANK, TEST: the next TRACK starts afresh
  }
}

}  // namespace stickies::projector

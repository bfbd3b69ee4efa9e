#include "supervision/reinit_machine.h"

#include <algorithm>

namespace stickies::supervision {

std::string_view toString(ReinitState s) {
  switch (s) {
    case ReinitState::kInit: return "INIT";
    case ReinitState::kTracking: return "TRACKING";
    case ReinitState::kLost: return "LOST";
    case ReinitState::kFailed: return "FAILED";
  }
  return "?";
}

ReinitMachine::ReinitMachine(const ReinitConfig& cfg, int64_t id_base) : cfg_(cfg), next_id_(id_base) {}

Quad ReinitMachine::rectAt(const Quad& where) const {
  double x0 = cfg_.rect[0].x(), x1 = x0, y0 = cfg_.rect[0].y(), y1 = y0, cx = 0, cy = 0;
  for (int k = 0; k < 4; ++k) {
    x0 = std::min(x0, cfg_.rect[k].x()), x1 = std::max(x1, cfg_.rect[k].x());
    y0 = std::min(y0, cfg_.rect[k].y()), y1 = std::max(y1, cfg_.rect[k].y());
    cx += where[k].x() / 4, cy += where[k].y() / 4;
  }
  const double w = x1 - x0, h = y1 - y0;
  const double x = std::clamp(cx - w / 2, 0.0, std::max(0.0, cfg_.projector_width - w));
  const double y = std::clamp(cy - h / 2, 0.0, std::max(0.0, cfg_.projector_height - h));
  return rectQuad(x, y, w, h);
}

ReinitAction ReinitMachine::startAttempt(double time_s, int n) {
  state_ = ReinitState::kInit;
  attempt_ = n;
  request_id_ = ++next_id_;
  attempt_started_ = time_s;
  ReinitAction a;
  a.kind = ReinitAction::Kind::kRequestInit;
  a.request_id = request_id_;
  a.rect = (n % 2 == 1 && last_good_) ? rectAt(*last_good_) : cfg_.rect;
  a.reacquire = cfg_.reacquire && !user_request_;
  return a;
}

ReinitAction ReinitMachine::lose(double time_s, const std::string& why) {
  state_ = ReinitState::kLost;  // observable only between here and the request below
  reason_ = why;
  lost_at_ = time_s;
  ++losses_;
  untracked_ = since_tracked_ = 0;
  ReinitAction a = startAttempt(time_s, 1);
  a.why = why;
  return a;
}

ReinitAction ReinitMachine::onFrame(const FrameReport& f) {
  if (!started_clock_) {
    started_clock_ = true;
    attempt_started_ = f.time_s;  // the start-up init's clock starts with the first frame
  }
  now_ = f.time_s;
  switch (state_) {
    case ReinitState::kFailed:
    case ReinitState::kLost: return {};
    case ReinitState::kTracking: {
      ++since_tracked_;
      if (f.kind == FrameReport::Kind::kTracked && f.templates_id == templates_id_) {
        untracked_ = 0;
        since_tracked_ = 0;
        if (!f.suspect && checkQuad(f.projector_corners) == QuadStatus::kOk) {
          good_.push_back(f.projector_corners);
          while (static_cast<int>(good_.size()) > cfg_.lost_after_frames) good_.pop_front();
          last_good_ = good_.front();
        }
      } else if (f.kind == FrameReport::Kind::kUntracked) {
        ++untracked_;
      }
      if (f.detector_lost && f.templates_id == templates_id_) return lose(f.time_s, "loss detector");
      if (untracked_ >= cfg_.lost_after_frames)
        return lose(f.time_s, std::to_string(untracked_) + " frames untracked");
      if (since_tracked_ >= cfg_.stall_frames)
        return lose(f.time_s, "no tracked frame for " + std::to_string(since_tracked_) + " frames");
      return {};
    }
    case ReinitState::kInit: {
      if (attempt_ == 0) {  // the start-up init: the projector cycles its init frames by itself
        if (cfg_.startup_fail_after_s > 0 && f.time_s - attempt_started_ >= cfg_.startup_fail_after_s) {
          state_ = ReinitState::kFailed;
          reason_ = "no initialisation within " + std::to_string(cfg_.startup_fail_after_s) + " s of start-up";
          return {ReinitAction::Kind::kFailed, request_id_, {}, reason_};
        }
        return {};
      }
      if (cfg_.fail_after_s > 0 && f.time_s - lost_at_ >= cfg_.fail_after_s) {
        state_ = ReinitState::kFailed;
        reason_ = "re-initialisation failed: " + std::to_string(attempt_) + " attempts in " +
                  std::to_string(f.time_s - lost_at_) + " s (after: " + reason_ + ")";
        return {ReinitAction::Kind::kFailed, request_id_, {}, reason_};
      }
      if (f.time_s - attempt_started_ >= cfg_.attempt_timeout_s) return startAttempt(f.time_s, attempt_ + 1);
      return {};
    }
  }
  return {};
}

ReinitAction ReinitMachine::onTemplates(int64_t templates_id, int64_t request_id) {
  if (state_ == ReinitState::kTracking && templates_id == templates_id_) return {};  // a republication
  const bool answers = state_ == ReinitState::kInit && request_id == (attempt_ == 0 ? -1 : request_id_);
  if (!answers) {
    ++ignored_;
    return {};
  }
  state_ = ReinitState::kTracking;
  user_request_ = false;
  templates_id_ = templates_id;
  untracked_ = since_tracked_ = 0;
  good_.clear();
  if (attempt_ > 0) {
    ++recoveries_;
    recovered_at_ = now_;
  }
  return {};
}

ReinitAction ReinitMachine::onUserRequest(double time_s, const std::string& who) {
  if (state_ == ReinitState::kFailed) return {};
  user_request_ = true;
  return lose(time_s, "requested by " + who);
}

ReinitAction ReinitMachine::onTakeover(double time_s, const std::string& why) {
  if (state_ == ReinitState::kFailed) return {};
  now_ = time_s;
  return lose(time_s, why);
}

}  // namespace stickies::supervision

#include "supervision/progress_watch.h"

#include <cstdio>

namespace stickies::supervision {

ProgressWatch::ProgressWatch(const ProgressWatchConfig& cfg) : cfg_(cfg) {}

size_t ProgressWatch::addStage(std::string name) {
  st_.push_back(Stage{std::move(name)});
  return st_.size() - 1;
}

void ProgressWatch::onInput(size_t i, double t_s) {
  Stage& s = st_.at(i);
  if (s.unanswered++ == 0) s.first_unanswered = t_s;
}

void ProgressWatch::onOutput(size_t i, double /*t_s*/) {
  Stage& s = st_.at(i);
  s.unanswered = 0;
  s.sampled = false;
}

void ProgressWatch::reset(size_t i) { onOutput(i, 0); }

bool ProgressWatch::needsSample(size_t i, double t_s) const {
  const Stage& s = st_.at(i);
  if (s.unanswered < cfg_.hang_inputs || t_s - s.first_unanswered < cfg_.hang_after_s) return false;
  return !s.sampled || t_s - s.sampled_at >= cfg_.confirm_s;
}

std::string ProgressWatch::onSample(size_t i, double t_s, const ProcSample& p) {
  Stage& s = st_.at(i);
  char why[160];
  const double quiet_ms = 1e3 * (t_s - s.first_unanswered);
  if (p.state == ProcSample::State::kStopped) {
    std::snprintf(why, sizeof why, "hung: stopped, %d inputs unanswered for %.0f ms", s.unanswered, quiet_ms);
    return why;
  }
  const bool still = p.state == ProcSample::State::kSleeping && p.cpu_ns >= 0;
  if (still && s.sampled && p.cpu_ns == s.cpu_ns) {
    std::snprintf(why, sizeof why, "hung: asleep on no CPU, %d inputs unanswered for %.0f ms", s.unanswered,
                  quiet_ms);
    return why;
  }
  // Running, waiting for a CPU, using CPU, gone or unknown: not a hang this
  // rule can tell; start the suspicion over from this sample.
  s.sampled = true;
  s.sampled_at = t_s;
  s.cpu_ns = p.cpu_ns;
  return "";
}

}  // namespace stickies::supervision

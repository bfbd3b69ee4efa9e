#include "control/plant_sim.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "util/stats.h"

namespace stickies::control {

Target Target::still() { return {}; }
Target Target::circle(double f_hz, double radius_mm) {
  Target t;
  t.kind = Kind::kCircle;
  t.frequency_hz = f_hz;
  t.amplitude = radius_mm;
  return t;
}
Target Target::shake(double f_hz, double amplitude_mm) {
  Target t;
  t.kind = Kind::kShake;
  t.frequency_hz = f_hz;
  t.amplitude = amplitude_mm;
  return t;
}
Target Target::spin(double f_hz, double amplitude_deg) {
  Target t;
  t.kind = Kind::kSpin;
  t.frequency_hz = f_hz;
  t.amplitude = amplitude_deg;
  return t;
}

std::string Target::name() const {
  switch (kind) {
    case Kind::kStatic: return "static";
    case Kind::kCircle: return "circle";
    case Kind::kShake: return "shake";
    case Kind::kSpin: return "spin";
  }
  return "?";
}

Quad Target::at(double t_frames) const {
  const double phase = 2.0 * std::numbers::pi * frequency_hz * t_frames / fps;
  const double h = half_size_mm;
  const std::array<Vec2, 4> plane{Vec2(-h, -h), Vec2(h, -h), Vec2(h, h), Vec2(-h, h)};
  Vec2 d(0.0, 0.0);
  double pitch = 0.0;
  switch (kind) {
    case Kind::kStatic: break;
    case Kind::kCircle: d = Vec2(amplitude * std::cos(phase), amplitude * std::sin(phase)); break;
    case Kind::kShake: d = Vec2(0.0, amplitude * std::sin(phase)); break;
    case Kind::kSpin: pitch = amplitude * std::numbers::pi / 180.0 * std::sin(phase); break;
  }
  const double c = std::cos(pitch), s = std::sin(pitch);
  Quad q;
  for (int i = 0; i < 4; ++i) {
    // Ry(pitch) about the sheet's centre, then the translation, then the pinhole.
    const double x = plane[i].x() * c + d.x(), y = plane[i].y() + d.y();
    const double z = distance_mm - plane[i].x() * s;
    q[i] = centre_px + static_offset_px + Vec2(focal_px * x / z, focal_px * y / z);
  }
  return q;
}

SimStats simulate(CornerController& controller, const Target& target, const PlantSimConfig& cfg, SimTrace* trace) {
  struct Command {
    double t;
    Quad c;
  };
  std::vector<Command> commands;
  commands.reserve(static_cast<size_t>(std::max(cfg.frames, 0)));
  Quad initial = target.at(0.0);
  for (Vec2& p : initial) p += cfg.initial_offset_px;
  // The latest command with t + L <= tau (the commands are in time order).
  auto shownAt = [&](double tau) -> const Quad& {
    for (auto it = commands.rbegin(); it != commands.rend(); ++it)
      if (it->t + cfg.latency_frames <= tau + 1e-9) return it->c;
    return initial;
  };

  std::mt19937_64 rng(cfg.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  controller.reset(initial);
  SimStats st;
  std::vector<double> err, obs;
  int gap = 1;
  for (int s = 0; s < cfg.frames; ++s) {
    const Quad truth = target.at(s);
    const Quad shown = shownAt(s);
    const double e = cornerRms(shown, truth);
    if (!std::isfinite(e) || e > cfg.diverged_px) {
      st.diverged = true;
      break;
    }
    Quad goal = truth;
    for (Vec2& p : goal) p += cfg.noise_px * Vec2(noise(rng), noise(rng));
    const bool dropped = cfg.drop_every > 0 && s > 0 && s % cfg.drop_every == 0;
    if (dropped) {
      ++gap;
    } else {
      const Quad c = controller.update(goal, shown, gap);
      gap = 1;
      if (controller.status() == ControlStatus::kHeldNonFinite) ++st.held;
      if (controller.status() == ControlStatus::kClamped) ++st.clamped;
      commands.push_back({static_cast<double>(s), c});
    }
    double acc = 0.0;
    const int n = std::max(1, cfg.substeps);
    for (int i = 0; i < n; ++i) {
      const double tau = s + static_cast<double>(i) / n;
      const double r = cornerRms(shownAt(tau), target.at(tau));
      acc += r * r;
    }
    if (s >= cfg.warmup_frames) {
      err.push_back(e);
      obs.push_back(std::sqrt(acc / n));
    }
    if (trace) {
      trace->t.push_back(s);
      trace->truth0.push_back(truth[0]);
      trace->goal0.push_back(goal[0]);
      trace->shown0.push_back(shown[0]);
      trace->error.push_back(e);
    }
    // Only the last few commands can still matter: keep the list short.
    if (commands.size() > 64) commands.erase(commands.begin(), commands.begin() + 32);
  }
  st.frames = static_cast<int>(err.size());
  // A run without frames keeps SimStats' zeros rather than NaN.
  const auto pct = [](const std::vector<double>& v, double q) { return v.empty() ? 0.0 : stats::percentile(v, q); };
  st.p50 = pct(err, 0.50);
  st.p95 = pct(err, 0.95);
  st.max = err.empty() ? 0.0 : *std::max_element(err.begin(), err.end());
  st.observer_p50 = pct(obs, 0.50);
  st.observer_p95 = pct(obs, 0.95);
  return st;
}

}  // namespace stickies::control

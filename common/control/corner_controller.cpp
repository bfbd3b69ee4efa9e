#include "control/corner_controller.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "geometry/homography.h"

namespace stickies::control {
namespace {


// Limits |v| to max (per corner, Euclidean); true when it did.
bool clampNorm(Vec2& v, double max) {
  const double n = v.norm();
  if (n <= max) return false;
  v *= max / n;
  return true;
}


double inRange(const Config& c, const std::string& key, double fallback, double lo, double hi, bool lo_open) {
  const double v = c.get<double>(key, fallback);
  if (!(lo_open ? v > lo : v >= lo) || !(v <= hi))  // NaN fails too
    throw ConfigError(c.where(key) + ": must be in " + (lo_open ? "(" : "[") + formatNumber(lo) + ", " +
                      formatNumber(hi) + "], got " + formatNumber(v));
  return v;
}

int intInRange(const Config& c, const std::string& key, int fallback, int lo, int hi) {
  const int v = c.get<int>(key, fallback);
  if (v < lo || v > hi)
    throw ConfigError(c.where(key) + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                      std::to_string(v));
  return v;
}

// ---------------------------------------------------------------------------
class PaperController final : public CornerController {
 public:
  explicit PaperController(const ControllerConfig& c) : cfg_(c) {}
  const char* name() const override { return "paper"; }

  void reset(const Quad& shown) override {
    now_ = 0;
    n_hist_ = 0;
    have_e_prev_ = false;
    if (allFinite(shown)) {
      c_ = shown;
      have_c_ = true;
      status_ = ControlStatus::kOk;
    } else {
      have_c_ = false;  // c_ keeps its last finite value
      status_ = ControlStatus::kHeldNonFinite;
    }
  }

  Quad update(const Quad& goal, const Quad& shown, int frames_since_last) override {
    if (!allFinite(goal) || !allFinite(shown)) {
      status_ = ControlStatus::kHeldNonFinite;
      return c_;
    }
    if (!have_c_) {  // reset() had no usable corners: start from what is shown
      c_ = shown;
      have_c_ = true;
    }
    const int g = std::max(1, frames_since_last);
    now_ += g;
    bool clamped = false;
    Quad e;
    for (int i = 0; i < 4; ++i) {
      Vec2 in_flight = Vec2::Zero();
      for (int j = 0; j < n_hist_; ++j)
        if (stamp_[j] >= now_ - cfg_.k) in_flight += u_hist_[j][i];
      e[i] = goal[i] - shown[i] - in_flight;
    }
    Quad u;
    for (int i = 0; i < 4; ++i) {
      const Vec2 de = have_e_prev_ ? Vec2((e[i] - e_prev_[i]) / g) : Vec2::Zero();
      u[i] = cfg_.kp * e[i] + cfg_.kd * de;
      if (!std::isfinite(u[i].x()) || !std::isfinite(u[i].y())) u[i].setZero();  // overflowed gains
      clamped |= clampNorm(u[i], cfg_.max_step_px * g);
      c_[i] += u[i];
    }
    e_prev_ = e;
    have_e_prev_ = true;
    // Keep the steps of the last k frames (k <= kMaxK entries: one per update).
    if (cfg_.k > 0) {
      int w = 0;
      for (int j = 0; j < n_hist_; ++j)
        if (stamp_[j] > now_ - cfg_.k) {
          stamp_[w] = stamp_[j];
          u_hist_[w] = u_hist_[j];
          ++w;
        }
      stamp_[w] = now_;
      u_hist_[w] = u;
      n_hist_ = w + 1;
    }
    status_ = clamped ? ControlStatus::kClamped : ControlStatus::kOk;
    return c_;
  }

 private:
  ControllerConfig cfg_;
  Quad c_{Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
  bool have_c_ = false;
  int64_t now_ = 0;
  std::array<Quad, kMaxK> u_hist_{};
  std::array<int64_t, kMaxK> stamp_{};
  int n_hist_ = 0;
  Quad e_prev_{};
  bool have_e_prev_ = false;
};

// ---------------------------------------------------------------------------
class PredictiveController final : public CornerController {
 public:
  explicit PredictiveController(const ControllerConfig& c) : cfg_(c) {}
  const char* name() const override { return "predictive"; }
  void setHorizonFrames(double frames) override {
    if (std::isfinite(frames)) cfg_.horizon_frames = std::clamp(frames, 0.0, 10.0);
  }

  void reset(const Quad& shown) override {
    now_ = 0;
    n_ = 0;
    if (allFinite(shown)) {
      c_ = shown;
      have_c_ = true;
      status_ = ControlStatus::kOk;
    } else {
      have_c_ = false;
      status_ = ControlStatus::kHeldNonFinite;
    }
  }

  Quad update(const Quad& goal, const Quad& /*shown: not needed, see header*/, int frames_since_last) override {
    if (!allFinite(goal)) {
      status_ = ControlStatus::kHeldNonFinite;
      return c_;
    }
    const int g = std::max(1, frames_since_last);
    now_ += g;
    // Drop goals that fell out of the window, append this one (oldest first).
    int w = 0;
    for (int j = 0; j < n_; ++j)
      if (now_ - t_[j] < cfg_.window) {
        t_[w] = t_[j];
        goals_[w] = goals_[j];
        ++w;
      }
    if (w == kMaxWindow) {  // cannot happen (window <= kMaxWindow), but never overrun
      for (int j = 1; j < w; ++j) t_[j - 1] = t_[j], goals_[j - 1] = goals_[j];
      --w;
    }
    t_[w] = now_;
    goals_[w] = goal;
    n_ = w + 1;

    // Least squares over tau = t - now (scaled by 1/window for conditioning)
    // with basis 1, tau, ..., tau^degree; unused degrees get an identity row
    // so that their coefficient is 0.
    // The degree grows with the history: a cubic through the first 4 noisy
    // goals extrapolates their noise many times over (measured in the loop,
    // static sheet: the first 6 frames after initialisation went from 0 to
    // 7 px of misalignment before the window filled). About six goals per
    // coefficient keep the extrapolation's noise gain small.
    const int deg = std::min(cfg_.degree, std::min(n_ - 1, n_ / 6));
    const double scale = 1.0 / cfg_.window;
    Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
    Eigen::Matrix<double, 4, 8> B = Eigen::Matrix<double, 4, 8>::Zero();
    for (int j = 0; j < n_; ++j) {
      const double tau = static_cast<double>(t_[j] - now_) * scale;
      Eigen::Vector4d phi = Eigen::Vector4d::Zero();
      double pw = 1.0;
      for (int d = 0; d <= deg; ++d, pw *= tau) phi(d) = pw;
      // Weight: 1 (uniform) or 1 - (age / window)^2 (tapered: recent goals count more).
      const double age = static_cast<double>(now_ - t_[j]) * scale;
      const double wt = cfg_.tapered ? 1.0 - age * age : 1.0;
      M.noalias() += wt * phi * phi.transpose();
      Eigen::Matrix<double, 1, 8> x;
      for (int i = 0; i < 4; ++i) x(2 * i) = goals_[j][i].x(), x(2 * i + 1) = goals_[j][i].y();
      B.noalias() += wt * phi * x;
    }
    for (int d = deg + 1; d < 4; ++d) M(d, d) = 1.0;
    const Eigen::Matrix<double, 4, 8> A = M.ldlt().solve(B);
    const double hs = cfg_.horizon_frames * scale;
    const Eigen::Vector4d at_h(0.0, hs, hs * hs, hs * hs * hs);  // p(h) - p(0)
    bool clamped = false;
    Quad c;
    for (int i = 0; i < 4; ++i) {
      const Vec2 p0(A(0, 2 * i), A(0, 2 * i + 1));
      Vec2 lead(at_h.dot(A.col(2 * i)), at_h.dot(A.col(2 * i + 1)));
      if (!std::isfinite(p0.x()) || !std::isfinite(p0.y())) {  // cannot happen for finite goals; never pass it on
        status_ = ControlStatus::kHeldNonFinite;
        return c_;
      }
      if (!std::isfinite(lead.x()) || !std::isfinite(lead.y())) lead.setZero();
      clamped |= clampNorm(lead, cfg_.max_lead_px);
      c[i] = p0 + lead;
      if (have_c_) {
        Vec2 step = c[i] - c_[i];
        if (clampNorm(step, cfg_.max_step_px * g)) {
          clamped = true;
          c[i] = c_[i] + step;
        }
      }
    }
    c_ = c;
    have_c_ = true;
    status_ = clamped ? ControlStatus::kClamped : ControlStatus::kOk;
    return c_;
  }

 private:
  ControllerConfig cfg_;
  Quad c_{Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
  bool have_c_ = false;
  int64_t now_ = 0;
  std::array<Quad, kMaxWindow> goals_{};
  std::array<int64_t, kMaxWindow> t_{};
  int n_ = 0;
};

}  // namespace

const char* toString(ControlStatus s) {
  switch (s) {
    case ControlStatus::kOk: return "ok";
    case ControlStatus::kClamped: return "clamped";
    case ControlStatus::kHeldNonFinite: return "held (non-finite input)";
  }
  return "?";
}

ControllerConfig parseControllerConfig(const Config& s) {
  s.rejectUnknown({"type", "k", "kp", "kd", "horizon_frames", "learn_horizon", "degree", "window", "tapered",
                    "max_lead_px", "max_step_px", "hide_content", "hide_drift_px", "show_within_px",
                    "hide_misaligned_px", "seq_restart_frames"});
  ControllerConfig c;
  c.type = s.get<std::string>("type", c.type);
  if (c.type != "paper" && c.type != "predictive")
    throw ConfigError(s.where("type") + ": expected paper or predictive, got '" + c.type + "'");
  c.k = intInRange(s, "k", c.k, 0, kMaxK);
  c.kp = inRange(s, "kp", c.kp, 0.0, 100.0, false);
  c.kd = inRange(s, "kd", c.kd, 0.0, 100.0, false);
  c.horizon_frames = inRange(s, "horizon_frames", c.horizon_frames, 0.0, 10.0, false);
  c.learn_horizon = s.get<bool>("learn_horizon", c.learn_horizon);
  c.degree = intInRange(s, "degree", c.degree, 0, 3);
  c.window = intInRange(s, "window", c.window, 1, kMaxWindow);
  c.tapered = s.get<bool>("tapered", c.tapered);
  if (c.window < c.degree + 1)
    throw ConfigError(s.where("window") + ": must be >= degree + 1 = " + std::to_string(c.degree + 1));
  c.max_lead_px = inRange(s, "max_lead_px", c.max_lead_px, 0.0, 1e4, true);
  c.max_step_px = inRange(s, "max_step_px", c.max_step_px, 0.0, 1e4, true);
  c.hide_content = s.get<bool>("hide_content", c.hide_content);
  c.hide_drift_px = inRange(s, "hide_drift_px", c.hide_drift_px, 0.0, 1e4, false);
  c.show_within_px = inRange(s, "show_within_px", c.show_within_px, 0.0, 1e4, true);
  c.hide_misaligned_px = inRange(s, "hide_misaligned_px", c.hide_misaligned_px, 0.0, 1e4, true);
  c.seq_restart_frames = intInRange(s, "seq_restart_frames", c.seq_restart_frames, 1, 1000000000);
  if (c.hide_misaligned_px < c.show_within_px)
    throw ConfigError(s.where("hide_misaligned_px") + ": must be >= show_within_px (" + formatNumber(c.show_within_px) +
                      ")");
  return c;
}

std::unique_ptr<CornerController> makeController(const ControllerConfig& c) {
  // A struct filled in code skips parseControllerConfig: the sizes bound fixed buffers.
  if (c.k < 0 || c.k > kMaxK) throw std::invalid_argument("controller k out of [0, kMaxK]");
  if (c.degree < 0 || c.degree > 3 || c.window < c.degree + 1 || c.window > kMaxWindow)
    throw std::invalid_argument("controller degree/window out of range");
  if (!(c.max_step_px > 0) || !(c.max_lead_px > 0) || !std::isfinite(c.kp) || !std::isfinite(c.kd) ||
      !std::isfinite(c.horizon_frames))
    throw std::invalid_argument("controller gains/limits not finite and positive");
  if (c.type == "paper") return std::make_unique<PaperController>(c);
  if (c.type == "predictive") return std::make_unique<PredictiveController>(c);
  throw std::invalid_argument("unknown controller type '" + c.type + "'");
}

std::optional<Quad> goalCorners(const Quad& fiducial_cam, const Quad& fiducial_proj, const Quad& surface_cam) {
  if (!allFinite(fiducial_cam) || !allFinite(fiducial_proj) || !allFinite(surface_cam)) return std::nullopt;
  const std::optional<Mat3> H = homographyFrom4(fiducial_cam, fiducial_proj);
  if (!H || !isUsableHomography(*H)) return std::nullopt;
  const Quad g = applyH(*H, surface_cam);
  if (!allFinite(g)) return std::nullopt;
  return g;
}

}  // namespace stickies::control

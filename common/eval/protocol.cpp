#include "eval/protocol.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "rig/patterns.h"
#include "rig/renderer.h"
#include "rig/scene.h"
#include "util/stats.h"

namespace stickies::eval {

const char* toString(Method m) {
  switch (m) {
    case Method::kBaseline: return "baseline";
    case Method::kProposed: return "proposed";
    case Method::kRefined: return "refined";
  }
  return "unknown";
}

std::optional<Method> parseMethod(const std::string& s) {
  if (s == "baseline") return Method::kBaseline;
  if (s == "proposed") return Method::kProposed;
  if (s == "refined") return Method::kRefined;
  return std::nullopt;
}

namespace {

constexpr int kTemplateSize = 112;

struct Capture {
  cv::Mat image;
  Quad fiducial_truth{};
};

// Everything rendered for one texture.
struct Dataset {
  Quad surface_truth{};
  std::vector<cv::Mat> white, black;
  std::vector<int> black_of_pair;  ///< template pair k: white[k] with black[black_of_pair[k]]
  // fiducial[f][p]: captures for sigma_f[f], polarity p (0 = F, 1 = ~F)
  std::vector<std::array<std::vector<Capture>, 2>> fiducial;
};

// splitmix64: independent, reproducible streams per (seed, ids).
uint64_t mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
uint64_t streamSeed(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0) {
  return mix(mix(mix(seed ^ mix(a)) ^ b) ^ c);
}

Quad perturb(const Quad& q, double sigma, cv::RNG& rng) {
  Quad out = q;
  for (Vec2& p : out) p += Vec2(rng.gaussian(sigma), rng.gaussian(sigma));
  return out;
}

Dataset renderDataset(const Protocol& p, const rig::RigConfig& rig_cfg, const TextureSpec& tex, size_t tex_index) {
  rig::RigConfig cfg = rig_cfg;
  cfg.texture_path = tex.path;
  cfg.texture_where = "--texture " + tex.name;
  cfg.plane_motion = {};
  cfg.camera_motion = {};
  // Any image, any aspect: the sheet's *shorter* side gets the configured
  // width, so the content rectangle fits on every texture.
  const cv::Mat probe = cv::imread(tex.path, cv::IMREAD_UNCHANGED);
  if (probe.empty()) throw std::runtime_error("--texture " + tex.name + ": cannot read image '" + tex.path + "'");
  if (probe.cols > probe.rows) cfg.plane_width_mm *= static_cast<double>(probe.cols) / probe.rows;
  const rig::Scene scene = rig::buildScene(cfg);
  const rig::FrameGeometry g = scene.at(0.0);
  const auto& K = cfg.camera.intrinsics();
  QuadLimits lim;
  lim.image_width = K.width_px;
  lim.image_height = K.height_px;
  lim.margin = -8.0;  // the quad and a small border must be in the image
  if (!g.surface_valid || checkQuad(g.surface_cam, lim) != QuadStatus::kOk)
    throw std::runtime_error("texture " + tex.name +
                             ": the content quad is not fully inside the camera image at the rest pose "
                             "(check the rig's camera placement and plane.content_rect_mm)");
  rig::RenderSettings rs = cfg.render;
  rs.seed = streamSeed(p.seed, 1000 + tex_index);
  rig::Renderer renderer(scene, rs);
  const cv::Size psize(cfg.projector.intrinsics().width_px, cfg.projector.intrinsics().height_px);
  Dataset d;
  d.surface_truth = g.surface_cam;
  cv::Mat pattern;
  uint64_t seq = 0;
  auto shoot = [&](const cv::Mat& pat) {
    cv::Mat img;
    renderer.render(g, pat, seq++, img);
    return img;
  };
  rig::makeWhite(pattern, psize);
  for (int k = 0; k < p.captures; ++k) d.white.push_back(shoot(pattern));
  rig::makeBlack(pattern, psize);
  for (int k = 0; k < p.captures; ++k) d.black.push_back(shoot(pattern));
  cv::RNG pair_rng(streamSeed(p.seed, 2000 + tex_index));
  for (int k = 0; k < p.captures; ++k) d.black_of_pair.push_back(pair_rng.uniform(0, p.captures));
  if (p.interference) {
    for (size_t f = 0; f < p.sigma_f.size(); ++f) {
      d.fiducial.emplace_back();
      for (int pol = 0; pol < 2; ++pol) {
        cv::RNG rng(streamSeed(p.seed, 3000 + tex_index, f, pol));
        for (int k = 0; k < p.captures; ++k) {
          // The wanted fiducial corners in the camera, mapped to the projector
          // through the sheet (H~pc, exact here), rendered, and mapped back as
          // the truth (equal up to rounding).
          std::optional<Quad> proj;
          for (int attempt = 0; attempt < 100 && !proj; ++attempt)
            proj = rig::cameraToProjector(g, perturb(d.surface_truth, p.sigma_f[f], rng));
          if (!proj) throw std::runtime_error("texture " + tex.name + ": cannot place the fiducial on the sheet");
          rig::makeFiducial(pattern, psize, *proj, pol == 0 ? Polarity::kF : Polarity::kNotF, p.surface.layout);
          Capture c;
          c.image = shoot(pattern);
          const auto truth = rig::projectorToCamera(g, *proj);
          if (!truth) throw std::runtime_error("texture " + tex.name + ": fiducial truth not computable");
          c.fiducial_truth = *truth;
          d.fiducial.back()[static_cast<size_t>(pol)].push_back(std::move(c));
        }
      }
    }
  }
  return d;
}

// Final worse than start, or a bail-out (whatever corners it returned).
bool diverged(const TrialCurve& c) { return c.bailed_out || !(c.rms.back() <= c.rms.front()); }

struct Condition {
  Method method;
  int polarity;  ///< 0 F, 1 ~F, -1 no interference
  size_t f;      ///< index into sigma_f (unused without interference)
  size_t s;      ///< index into sigma_s
};

// One worker's trackers, one pair per template pair, built on first use.
class TrackerCache {
 public:
  TrackerCache(const Protocol& p, const Dataset& d) : p_(p), d_(d), slots_(3 * static_cast<size_t>(p.captures)) {}
  struct Slot {
    std::unique_ptr<SurfaceTracker> surface;
    std::unique_ptr<FiducialTracker> fiducial;
  };
  Slot& get(Method m, int k) {
    Slot& s = slots_[static_cast<size_t>(m) * p_.captures + k];
    if (!s.surface) {
      const auto t = makeTemplates(d_.white[k], d_.black[d_.black_of_pair[k]], d_.surface_truth, kTemplateSize);
      if (!t) throw std::runtime_error("evaluation: templates could not be sampled at the true quad");
      SurfaceTrackerConfig sc = p_.surface;
      sc.pixel_selection = sc.gain = (m != Method::kBaseline);
      sc.iterations = p_.iterations;
      FiducialTrackerConfig fc = p_.fiducial;
      fc.iterations = p_.iterations;
      s.surface = std::make_unique<SurfaceTracker>(sc);
      s.fiducial = std::make_unique<FiducialTracker>(fc);
      if (!s.surface->setTemplates(*t) || !s.fiducial->setTemplates(*t))
        throw std::runtime_error("evaluation: templates rejected");
    }
    return s;
  }

 private:
  const Protocol& p_;
  const Dataset& d_;
  std::vector<Slot> slots_;
};

ResultRow runCondition(const Protocol& p, const Dataset& d, const std::string& tex_name, size_t tex_index,
                       const Condition& c, TrackerCache& cache, FrameRoi& roi) {
  ResultRow row;
  row.method = c.method;
  row.texture = tex_name;
  row.interference = c.polarity >= 0;
  row.polarity = c.polarity < 0 ? "none" : (c.polarity == 0 ? "F" : "~F");
  row.sigma_f = row.interference ? p.sigma_f[c.f] : std::numeric_limits<double>::quiet_NaN();
  row.sigma_s = p.sigma_s[c.s];
  row.trials = p.trials;
  std::vector<Trial> trials;
  trials.reserve(static_cast<size_t>(p.trials));
  // The same trial stream for both methods: the same captures and starts.
  const uint64_t cond_key = (static_cast<uint64_t>(c.polarity + 1) << 16) ^ (c.f << 8) ^ c.s;
  for (int t = 0; t < p.trials; ++t) {
    cv::RNG rng(streamSeed(p.seed, 4000 + tex_index, cond_key, static_cast<uint64_t>(t)));
    const int k = rng.uniform(0, p.captures);
    const Quad start = perturb(d.surface_truth, row.sigma_s, rng);
    const cv::Mat* image;
    Quad fid_truth{};
    Polarity pol = Polarity::kF;
    if (row.interference) {
      const auto& set = d.fiducial[c.f][static_cast<size_t>(c.polarity)];
      const Capture& cap = set[static_cast<size_t>(rng.uniform(0, p.captures))];
      image = &cap.image;
      fid_truth = cap.fiducial_truth;
      pol = c.polarity == 0 ? Polarity::kF : Polarity::kNotF;
    } else {
      // Another all-on capture than the template's (when there is one).
      const int j = p.captures > 1 ? (k + 1 + rng.uniform(0, p.captures - 1)) % p.captures : k;
      image = &d.white[static_cast<size_t>(j)];
    }
    TrackerCache::Slot& slot = cache.get(c.method, k);
    roi.buildFull(*image);
    Trial trial;
    esm::Result s = slot.surface->track(roi, pol, start, start);
    trial.surface = trialCurve(s, d.surface_truth, p.iterations);
    if (c.method == Method::kRefined) {
      // Place the mask at the fiducial found from the first surface
      // estimate, and track the surface again from that estimate. The curve
      // is both passes end to end (2 x iterations updates); a bail-out of
      // either pass fails the trial.
      const esm::Result f1 = slot.fiducial->track(roi, pol, s.corners, s.corners);
      if (f1.ok()) s = slot.surface->track(roi, pol, s.corners, f1.corners);
      const TrialCurve second = trialCurve(s, d.surface_truth, p.iterations);
      trial.surface.rms.insert(trial.surface.rms.end(), second.rms.begin() + 1, second.rms.end());
      trial.surface.bailed_out = trial.surface.bailed_out || second.bailed_out;
    }
    if (row.interference && !diverged(trial.surface)) {
      const esm::Result f = slot.fiducial->track(roi, pol, s.corners, s.corners);
      trial.fiducial = trialCurve(f, fid_truth, p.iterations);
    }
    trials.push_back(std::move(trial));
  }
  ConditionStats st = summariseCondition(trials, row.interference, p.surface_converged_px, p.fiducial_converged_px);
  row.surface = std::move(st.surface);
  row.fiducial = std::move(st.fiducial);
  return row;
}

}  // namespace

TrialCurve trialCurve(const esm::Result& r, const Quad& truth, int iterations) {
  TrialCurve c;
  c.rms.resize(static_cast<size_t>(iterations) + 1);
  for (int k = 0; k <= iterations; ++k)
    c.rms[static_cast<size_t>(k)] = cornerRms(r.corners_by_iteration[static_cast<size_t>(k)], truth);
  c.bailed_out = !r.ok();
  return c;
}

CurveStats summarise(const std::vector<TrialCurve>& curves, double converged_px, int trials) {
  CurveStats s;
  s.tracked = static_cast<int>(curves.size());
  s.trials = trials > 0 ? trials : s.tracked;
  if (curves.empty()) {
    s.final_rms_median = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  const size_t len = curves.front().rms.size();
  s.rms_by_iteration.assign(len, 0.0);
  int kept = 0, conv = 0, div = 0, bail = 0;
  std::vector<double> finals;
  for (const auto& c : curves) {
    const bool d = diverged(c);
    finals.push_back(c.bailed_out ? std::numeric_limits<double>::infinity() : c.rms.back());
    div += d;
    bail += c.bailed_out;
    conv += !c.bailed_out && c.rms.back() < converged_px;
    if (d) continue;
    ++kept;
    for (size_t i = 0; i < len; ++i) s.rms_by_iteration[i] += c.rms[i];
  }
  for (double& v : s.rms_by_iteration) v = kept ? v / kept : std::numeric_limits<double>::quiet_NaN();
  s.final_rms_median = stats::median(std::move(finals));
  s.converged = static_cast<double>(conv) / s.trials;
  s.converged_given_surface = static_cast<double>(conv) / s.tracked;
  s.diverged = static_cast<double>(div) / s.trials;
  s.bailed_out = static_cast<double>(bail) / s.trials;
  return s;
}

ConditionStats summariseCondition(const std::vector<Trial>& trials, bool interference, double surface_converged_px,
                                  double fiducial_converged_px) {
  std::vector<TrialCurve> surface, fiducial;
  for (const Trial& t : trials) {
    surface.push_back(t.surface);
    if (t.fiducial) fiducial.push_back(*t.fiducial);
  }
  const int n = static_cast<int>(trials.size());
  ConditionStats st;
  st.surface = summarise(surface, surface_converged_px, n);
  if (interference) st.fiducial = summarise(fiducial, fiducial_converged_px, n);
  return st;
}

std::vector<ResultRow> run(const Protocol& p, const rig::RigConfig& rig, const Progress& progress) {
  if (p.textures.empty()) throw std::runtime_error("evaluation: no texture given");
  if (p.trials < 1 || p.captures < 1 || p.iterations < 1 || p.iterations > esm::kMaxIterations)
    throw std::runtime_error("evaluation: trials and captures must be >= 1, iterations in [1, " +
                             std::to_string(esm::kMaxIterations) + "]");
  if (p.sigma_s.empty() || (p.interference && p.sigma_f.empty()) || p.methods.empty())
    throw std::runtime_error("evaluation: empty sigma or method list");
  std::vector<Condition> conds;
  for (Method m : p.methods)
    for (size_t s = 0; s < p.sigma_s.size(); ++s) {
      if (p.no_interference) conds.push_back({m, -1, 0, s});
      if (p.interference)
        for (size_t f = 0; f < p.sigma_f.size(); ++f)
          for (int pol = 0; pol < 2; ++pol) conds.push_back({m, pol, f, s});
    }
  const int total = static_cast<int>(conds.size() * p.textures.size());
  std::vector<ResultRow> rows(static_cast<size_t>(total));
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  for (size_t ti = 0; ti < p.textures.size(); ++ti) {
    const Dataset d = renderDataset(p, rig, p.textures[ti], ti);
    std::atomic<size_t> next{0};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto worker = [&] {
      TrackerCache cache(p, d);
      FrameRoi roi(d.white.front().cols, d.white.front().rows);
      try {
        for (size_t ci; (ci = next.fetch_add(1)) < conds.size();) {
          ResultRow row = runCondition(p, d, p.textures[ti].name, ti, conds[ci], cache, roi);
          const int n = ++done;
          if (progress) {
            std::lock_guard<std::mutex> lock(progress_mutex);
            progress(n, total, row);
          }
          rows[ti * conds.size() + ci] = std::move(row);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = conds.size();
      }
    };
    const int nt = std::max(1, p.threads);
    std::vector<std::thread> pool;
    for (int i = 1; i < nt; ++i) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
    if (error) std::rethrow_exception(error);
  }
  return rows;
}

}  // namespace stickies::eval

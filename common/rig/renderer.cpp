#include "rig/renderer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rig/random.h"
#include "rig/render_kernels.h"

namespace stickies::rig {
namespace {

// 64 Ki Gaussian values (256 KiB, stays in L2); each row reads width values
// from a random offset, so rows and frames get different noise without a
// per-pixel generator.
constexpr uint32_t kGaussTable = 1u << 16;

void require(bool ok, const char* field, const std::string& what) {
  if (!ok) throw std::invalid_argument(std::string("render settings: ") + field + ": " + what);
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

void validate(const RenderSettings& s) {
  require(finite(s.ambient_dn) && s.ambient_dn >= 0, "ambient_dn", "must be >= 0");
  require(finite(s.projector_dn) && s.projector_dn >= 0, "projector_dn", "must be >= 0");
  require(finite(s.gain) && s.gain > 0, "gain", "must be > 0");
  require(finite(s.background_dn) && s.background_dn >= 0, "background_dn", "must be >= 0");
  require(finite(s.blur_sigma_px) && s.blur_sigma_px >= 0 && s.blur_sigma_px <= 10, "blur_sigma_px",
          "must be in [0, 10]");
  require(finite(s.shot_noise_dn_per_electron) && s.shot_noise_dn_per_electron >= 0, "shot_noise_dn_per_electron",
          "must be >= 0");
  require(finite(s.read_noise_dn) && s.read_noise_dn >= 0, "read_noise_dn", "must be >= 0");
  require(s.projector_samples == 1 || s.projector_samples == 4, "projector_samples", "must be 1 or 4");
}

Renderer::Renderer(const Scene& scene, const RenderSettings& settings)
    : scene_(scene),
      s_(settings),
      width_(scene.cameraRest().intrinsics().width_px),
      height_(scene.cameraRest().intrinsics().height_px) {
  validate(s_);
  if (width_ <= 0 || height_ <= 0) throw std::invalid_argument("renderer: camera image size must be positive");
  const auto& pk = scene.projector().intrinsics();
  if (pk.width_px <= 0 || pk.height_px <= 0) throw std::invalid_argument("renderer: projector image size must be positive");
  // The SIMD projector lookup computes byte offsets in float (exact < 2^24).
  if (static_cast<int64_t>((pk.width_px + 3) & ~3) * pk.height_px >= (int64_t{1} << 24))
    throw std::invalid_argument("renderer: projector image larger than 16 Mpx");

  // Gaussian truncated at 3 sigma, normalised to sum 1 (blur keeps the mean).
  radius_ = s_.blur_sigma_px > 0 ? std::max(1, static_cast<int>(std::ceil(3.0 * s_.blur_sigma_px))) : 0;
  weights_.assign(static_cast<size_t>(radius_) + 1, 1.0f);
  if (radius_ > 0) {
    double sum = 0.0;
    std::vector<double> w(static_cast<size_t>(radius_) + 1);
    for (int k = 0; k <= radius_; ++k) {
      w[static_cast<size_t>(k)] = std::exp(-0.5 * k * k / (s_.blur_sigma_px * s_.blur_sigma_px));
      sum += (k == 0 ? 1.0 : 2.0) * w[static_cast<size_t>(k)];
    }
    for (int k = 0; k <= radius_; ++k) weights_[static_cast<size_t>(k)] = static_cast<float>(w[static_cast<size_t>(k)] / sum);
  }
  const int taps = 2 * radius_ + 1;
  ring_.assign(static_cast<size_t>(taps) * static_cast<size_t>(width_), 0.0f);
  row_.assign(static_cast<size_t>(width_ + 2 * radius_), 0.0f);
  row_ptrs_.assign(static_cast<size_t>(taps), nullptr);
  ring_bg_.assign(static_cast<size_t>(taps), 0);
  const size_t lanes = kernels::GeometryScratch::kScratchLanes;
  const size_t padded = (static_cast<size_t>(width_) + lanes - 1) / lanes * lanes;
  scratch_i_.assign(5 * padded, -1);
  scratch_f_.assign(2 * padded, 0.0f);
  scratch_.texel = scratch_i_.data();
  for (int k = 0; k < 4; ++k) scratch_.byte[k] = scratch_i_.data() + (k + 1) * padded;
  scratch_.au = scratch_f_.data();
  scratch_.av = scratch_f_.data() + padded;

  gauss_.resize(kGaussTable + static_cast<size_t>(width_));
  Xoshiro256 rng(s_.seed ^ 0x6a09e667f3bcc909ull);
  for (float& g : gauss_) g = static_cast<float>(rng.gaussian());
  // Whole 32-bit words (see render()): width rounded up to 4 bytes.
  pattern_copy_.create(pk.height_px, (pk.width_px + 3) & ~3, CV_8UC1);
  pattern_copy_ = pattern_copy_.colRange(0, pk.width_px);
  updateLight();
}

void Renderer::setGain(double gain) {
  if (!(std::isfinite(gain) && gain > 0)) throw std::invalid_argument("render settings: gain: must be > 0");
  s_.gain = gain;
  updateLight();
}

void Renderer::updateLight() {
  unlit_ = static_cast<float>(s_.gain * s_.ambient_dn);
  per_level_ = static_cast<float>(s_.gain * s_.projector_dn / 255.0);
  background_ = static_cast<float>(s_.gain * s_.background_dn);
  // A background row through the same kernels as any row (so its bytes are
  // the same as before this shortcut existed).
  const size_t w = static_cast<size_t>(width_);
  bg_row_.assign(w, background_);
  if (radius_ > 0) {
    float* row = row_.data() + radius_;
    std::fill(row_.begin(), row_.end(), background_);
    kernels::blurRow(row, weights_.data(), radius_, bg_row_.data(), w);
  }
  std::fill(row_ptrs_.begin(), row_ptrs_.end(), bg_row_.data());
  std::fill(ring_bg_.begin(), ring_bg_.end(), 0);  // the ring's background rows are the old light's
  bg_signal_.assign(w, 0.0f);
  bg_sigma_.assign(w, 0.0f);
  kernels::sensorPrepare(row_ptrs_.data(), weights_.data(), radius_, s_.noise,
                         static_cast<float>(s_.shot_noise_dn_per_electron),
                         static_cast<float>(s_.read_noise_dn * s_.read_noise_dn), bg_signal_.data(), bg_sigma_.data(),
                         w);
}

int Renderer::chooseLevel(const FrameGeometry& g) const {
  // Texels per camera pixel (square root of the area ratio) at the sheet's
  // centre; the level is the nearest power of two, as in mip-mapping.
  const auto c = g.camera.project(g.plane_to_world.t);
  if (!c || !g.homographies.plane_visible) return 0;
  const Mat3& h = g.homographies.cam_to_texel;
  auto map = [&](double x, double y) {
    const Vec3 q = h * Vec3(x, y, 1.0);
    return Vec2(q.x() / q.z(), q.y() / q.z());
  };
  const Vec2 p0 = map(c->x(), c->y()), px = map(c->x() + 1, c->y()), py = map(c->x(), c->y() + 1);
  const double det = std::abs((px - p0).x() * (py - p0).y() - (px - p0).y() * (py - p0).x());
  if (!(std::isfinite(det) && det > 0)) return 0;
  const int level = static_cast<int>(std::lround(0.5 * std::log2(det)));
  return std::clamp(level, 0, scene_.plane().levels() - 1);
}

bool Renderer::sheetSpan(int y, int& x0, int& x1) const {
  // Only the columns where the sheet can be go through the kernel; the rest
  // of the row is background (most of a frame with the default sheet).
  x0 = 0;
  x1 = width_;
  if (span_valid_) {
    double lo = 1e30, hi = -1e30;
    for (int i = 0; i < 4; ++i) {  // convex quad: the row meets it in one interval
      const Vec2& a = sheet_cam_[i];
      const Vec2& b = sheet_cam_[(i + 1) % 4];
      if ((a.y() - y) * (b.y() - y) > 0.0) continue;  // edge entirely above or below
      if (a.y() == b.y()) {
        lo = std::min({lo, a.x(), b.x()});
        hi = std::max({hi, a.x(), b.x()});
        continue;
      }
      const double x = a.x() + (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y());
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    // 2 px of margin: the kernel decides per pixel, the span only skips.
    x0 = lo > hi ? 0 : std::clamp(static_cast<int>(std::floor(lo)) - 2, 0, width_);
    x1 = lo > hi ? 0 : std::clamp(static_cast<int>(std::ceil(hi)) + 3, x0, width_);
  }
  return x1 > x0;
}

void Renderer::renderRow(int y, int x0, int x1, const Mat3& ht, const Mat3& hp, bool lit, const cv::Mat& pattern,
                         float* dst) {
  std::fill(dst, dst + x0, background_);
  std::fill(dst + x1, dst + width_, background_);
  if (x1 <= x0) return;

  // Row bases in double (at column x0), per-pixel steps in float: each pixel
  // is one multiply-add from the row base, so no error accumulates.
  const double yd = y, xd = x0;
  kernels::GeometryRow p;
  p.tu = static_cast<float>(ht(0, 0) * xd + ht(0, 1) * yd + ht(0, 2));
  p.tv = static_cast<float>(ht(1, 0) * xd + ht(1, 1) * yd + ht(1, 2));
  p.tw = static_cast<float>(ht(2, 0) * xd + ht(2, 1) * yd + ht(2, 2));
  p.du = static_cast<float>(ht(0, 0));
  p.dv = static_cast<float>(ht(1, 0));
  p.dw = static_cast<float>(ht(2, 0));
  p.samples = s_.projector_samples;
  for (int k = 0; k < (p.samples == 4 ? 2 : 1); ++k) {
    const double ys = p.samples == 4 ? yd + (k == 0 ? -0.25 : 0.25) : yd;
    p.pu[k] = static_cast<float>(hp(0, 0) * xd + hp(0, 1) * ys + hp(0, 2));
    p.pv[k] = static_cast<float>(hp(1, 0) * xd + hp(1, 1) * ys + hp(1, 2));
    p.pw[k] = static_cast<float>(hp(2, 0) * xd + hp(2, 1) * ys + hp(2, 2));
  }
  p.dpu = static_cast<float>(hp(0, 0));
  p.dpv = static_cast<float>(hp(1, 0));
  p.dpw = static_cast<float>(hp(2, 0));
  // The sheet spans [-0.5, cols - 0.5] level-0 texels (pixel-centre convention).
  const cv::Size tsz = scene_.plane().textureSize();
  const float scale = static_cast<float>(tex_->scale);
  constexpr float pad = TextureLevel::kPad;
  p.umin = -0.5f * scale + pad;
  p.umax = (static_cast<float>(tsz.width) - 0.5f) * scale + pad;
  p.vmin = -0.5f * scale + pad;
  p.vmax = (static_cast<float>(tsz.height) - 0.5f) * scale + pad;
  p.quads = tex_->quads.ptr<uint64_t>(0);
  p.quad_stride = static_cast<int32_t>(tex_->quads.step[0] / sizeof(uint64_t));
  const uintptr_t addr = reinterpret_cast<uintptr_t>(pattern.data);
  p.pat_words = reinterpret_cast<const uint32_t*>(addr & ~uintptr_t{3});
  p.pat_offset = static_cast<int32_t>(addr & 3u);
  p.pat_stride = static_cast<int32_t>(pattern.step[0]);
  p.pat_w = static_cast<float>(pattern.cols);
  p.pat_h = static_cast<float>(pattern.rows);
  p.lit = lit;
  p.unlit = unlit_ / 65535.0f;  // the quads hold 65535 rho
  p.per_level = per_level_ / 65535.0f;
  p.background = background_;
  p.scratch = &scratch_;
  kernels::geometryRow(p, dst + x0, static_cast<size_t>(x1 - x0));
}

void Renderer::render(const FrameGeometry& g, const cv::Mat& pattern, uint64_t frame_seq, cv::Mat& out) {
  const auto& pk = scene_.projector().intrinsics();
  if (pattern.type() != CV_8UC1 || pattern.cols != pk.width_px || pattern.rows != pk.height_px)
    throw std::invalid_argument("renderer: the pattern must be CV_8UC1 of the projector's size");
  if (out.type() != CV_8UC1 || out.cols != width_ || out.rows != height_) out.create(height_, width_, CV_8UC1);
  // The projector lookup gathers aligned 32-bit words; a pattern whose
  // buffer does not consist of whole words is copied into one that does.
  const bool words_ok = pattern.isContinuous() && (reinterpret_cast<uintptr_t>(pattern.data) & 3u) == 0 &&
                        (pattern.total() & 3u) == 0;
  if (!words_ok) pattern.copyTo(pattern_copy_);
  const cv::Mat& pat = words_ok ? pattern : pattern_copy_;

  level_ = chooseLevel(g);
  last_level_ = level_;
  tex_ = &scene_.plane().level(level_);
  // Camera px -> padded texel of the chosen level: u' = scale u_0 + pad.
  Mat3 m = Mat3::Identity();
  m(0, 0) = m(1, 1) = tex_->scale;
  m(0, 2) = m(1, 2) = TextureLevel::kPad;
  const bool visible = g.homographies.plane_visible;
  const Mat3 ht = visible ? Mat3(m * g.homographies.cam_to_texel) : Mat3(Mat3::Zero());  // w = 0: background
  const Mat3& hp = g.homographies.cam_to_projector;
  // The sheet's outline in the camera, when all of it is in front of the
  // camera (then its image is a convex quad); otherwise every column is tried.
  span_valid_ = visible;
  const double hw = 0.5 * scene_.plane().widthMm(), hh = 0.5 * scene_.plane().heightMm();
  const Vec2 outline[4] = {Vec2(-hw, -hh), Vec2(hw, -hh), Vec2(hw, hh), Vec2(-hw, hh)};
  for (int i = 0; i < 4 && span_valid_; ++i) {
    const auto c = g.camera.project(TexturedPlane::toWorld(g.plane_to_world, outline[i]));
    if (c && std::isfinite(c->x()) && std::isfinite(c->y()))
      sheet_cam_[i] = *c;
    else
      span_valid_ = false;
  }
  const bool lit = g.homographies.projector_lights_visible_face;

  uint64_t key_state = s_.seed;
  Xoshiro256 rng(splitmix64(key_state) ^ (frame_seq * 0xd1b54a32d192ed03ull));
  const float shot = static_cast<float>(s_.shot_noise_dn_per_electron);
  const float read2 = static_cast<float>(s_.read_noise_dn * s_.read_noise_dn);

  const int r = radius_, taps = 2 * r + 1, W = width_, H = height_;
  const size_t wz = static_cast<size_t>(W);
  auto ringRow = [&](int y) { return ring_.data() + static_cast<size_t>(y % taps) * wz; };
  auto produce = [&](int y) {
    int x0 = 0, x1 = 0;
    const bool sheet = sheetSpan(y, x0, x1) || !s_.background_shortcut;
    uint8_t& holds_bg = ring_bg_[static_cast<size_t>(y % taps)];
    if (!sheet) {  // all background: the row every frame has, already there when the slot held it last
      if (!holds_bg) std::copy(bg_row_.begin(), bg_row_.end(), ringRow(y));
      holds_bg = 1;
      return;
    }
    holds_bg = 0;
    if (r == 0) {
      renderRow(y, x0, x1, ht, hp, lit, pat, ringRow(y));
      return;
    }
    float* row = row_.data() + r;
    renderRow(y, x0, x1, ht, hp, lit, pat, row);
    for (int k = 1; k <= r; ++k) {  // replicate the border for the horizontal pass
      row[-k] = row[0];
      row[W - 1 + k] = row[W - 1];
    }
    kernels::blurRow(row, weights_.data(), r, ringRow(y), wz);
  };
  auto emit = [&](int j) {
    bool all_bg = true;
    for (int k = -r; k <= r; ++k) {
      const int yy = std::clamp(j + k, 0, H - 1);
      row_ptrs_[static_cast<size_t>(k + r)] = ringRow(yy);
      all_bg = all_bg && ring_bg_[static_cast<size_t>(yy % taps)];
    }
    const float* gauss = s_.noise ? gauss_.data() + (rng.next() >> 48) : nullptr;  // offset in [0, 2^16)
    if (all_bg) {
      kernels::sensorRowUniform(bg_signal_.data(), bg_sigma_.data(), gauss, out.ptr<uint8_t>(j), wz);
    } else {
      kernels::sensorRow(row_ptrs_.data(), weights_.data(), r, gauss, shot, read2, out.ptr<uint8_t>(j), wz);
    }
  };
  for (int y = 0; y < H; ++y) {
    produce(y);
    if (y >= r) emit(y - r);
  }
  for (int j = std::max(0, H - r); j < H; ++j) emit(j);
}

}  // namespace stickies::rig

#pragma once
// Image formation of the virtual camera, per camera pixel x:
//
//   E(x) = g * rho(x) * (A + P * p(x))        on the sheet, lit
//   E(x) = g * rho(x) * A                     on the sheet, not reached by the projector
//   E(x) = g * B                              off the sheet
//   S    = blur_sigma (x) E                   optics (separable Gaussian)
//   I(x) = clamp(round(S + sqrt(k S + r^2) n(x)), 0, 255),   n ~ N(0, 1)
//
// rho: reflectance of the texture (bilinear, from the pyramid level whose
// texels are about one camera pixel), p: pattern value in [0, 1] at the
// projector pixel that lights the point (nearest pixel, or the mean of a
// 2x2 supersample), A / P: 8-bit value of white paper under ambient light /
// added by a fully lit projector pixel, g: gain (exposure x analogue gain
// relative to the operating point), B: background, k: shot noise (DN per
// electron), r: read noise (DN).
//
// Per frame the cost is two homographies per pixel (incremental along rows),
// a bilinear texture lookup, a projector lookup and a multiply, then one
// fused pass for blur + noise + quantisation over a rolling window of rows.
// Nothing is allocated per frame; noise comes from a precomputed Gaussian
// table read at a random offset per row (xoshiro256** seeded by
// (seed, frame_seq)), so the same seed and sequence number give the same
// image.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "rig/render_kernels.h"
#include "rig/scene.h"

namespace stickies::rig {

struct RenderSettings {
  double ambient_dn = 60.0;     ///< white paper, unlit (paper: ~60)
  double projector_dn = 90.0;   ///< added on white paper by a lit projector pixel (paper: ~150 lit)
  double gain = 1.0;            ///< linear, relative to the operating point above
  double background_dn = 10.0;  ///< where the camera does not see the sheet
  double blur_sigma_px = 0.6;   ///< optical blur, camera px; 0 = off
  bool noise = true;
  double shot_noise_dn_per_electron = 0.05;  ///< shot-noise variance = this x signal (DN^2)
  double read_noise_dn = 1.0;                ///< read-noise standard deviation, DN
  uint64_t seed = 1;
  /// Projector samples per camera pixel: 1 (nearest at the pixel centre) or
  /// 4 (2x2 at +-1/4 px, averaged: projected edges keep sub-pixel position).
  int projector_samples = 4;
  /// Rows whose blur window holds only background skip the geometry and
  /// blur kernels (same bytes: tests/common/rig/test_render_fast_paths.cpp).
  /// false: every row through every kernel, the reference the shortcut is
  /// tested and benchmarked against. Not a config key.
  bool background_shortcut = true;
};

/// Throws std::invalid_argument naming the field for an unusable value.
void validate(const RenderSettings& s);

class Renderer {
 public:
  /// Allocates every buffer; `scene` must outlive the renderer (the texture
  /// pyramid is read from it).
  explicit Renderer(const Scene& scene, const RenderSettings& settings = {});

  /// Renders one camera frame into `out` (CV_8UC1, camera size; created only
  /// if it has another size or type, so a preallocated Mat is never
  /// reallocated). `pattern`: the projector image of this frame, CV_8UC1,
  /// projector size, 0..255 = fraction of the exposure a pixel is on.
  /// `frame_seq` keys the noise.
  void render(const FrameGeometry& g, const cv::Mat& pattern, uint64_t frame_seq, cv::Mat& out);

  const RenderSettings& settings() const { return s_; }
  /// Per-frame gain (e.g. from the capture settings); no allocation.
  void setGain(double gain);
  /// The pyramid level used for the last frame (for tests and tools).
  int lastTextureLevel() const { return last_level_; }

 private:
  /// The columns [x0, x1) of row y where the sheet can be; false when none.
  bool sheetSpan(int y, int& x0, int& x1) const;
  void renderRow(int y, int x0, int x1, const Mat3& cam_to_texel, const Mat3& cam_to_proj, bool lit,
                 const cv::Mat& pattern, float* dst);
  int chooseLevel(const FrameGeometry& g) const;
  void updateLight();  // the light constants from gain, A, P, B

  const Scene& scene_;
  RenderSettings s_;
  int width_, height_;
  int radius_;                         ///< blur radius, px (0 without blur)
  std::vector<float> weights_;         ///< radius_ + 1 taps, centre first
  std::vector<float> gauss_;           ///< N(0,1) table, kGaussTable + width_ values
  std::vector<float> ring_;            ///< (2 radius_ + 1) rows of width_, horizontally blurred
  std::vector<float> row_;             ///< one radiance row with radius_ replicated values each side
  std::vector<const float*> row_ptrs_; ///< 2 radius_ + 1 pointers into ring_
  std::vector<int32_t> scratch_i_;     ///< texel and projector offsets of one row
  std::vector<float> scratch_f_;       ///< bilinear weights of one row
  kernels::GeometryScratch scratch_;
  // Rows whose whole blur window is background (most of a frame): their
  // horizontally blurred row, and the sensor's signal and noise sigma, are
  // the same every frame (kernels::sensorPrepare), so such a row costs only
  // the noise. Remade when the light changes (setGain).
  std::vector<float> bg_row_;          ///< horizontally blurred background row (width_)
  std::vector<float> bg_signal_, bg_sigma_;
  std::vector<uint8_t> ring_bg_;       ///< per ring row: it holds bg_row_ (kept across frames: not copied again)
  float unlit_ = 0.0f, per_level_ = 0.0f, background_ = 0.0f;  ///< g A, g P / 255, g B
  cv::Mat pattern_copy_;               ///< word-aligned copy of an odd pattern (rarely used)
  int level_ = 0;
  int last_level_ = 0;
  const TextureLevel* tex_ = nullptr;
  Quad sheet_cam_{};         ///< the sheet's corners in the camera this frame, px
  bool span_valid_ = false;  ///< sheet_cam_ usable (all in front of the camera)
};

}  // namespace stickies::rig

#include "content/audio_spectrum_source.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <spdlog/fmt/fmt.h>

namespace stickies::content {

AudioSpectrumSource::AudioSpectrumSource(const std::string& wav_path, cv::Size size, SpectrumStyle style)
    : path_(wav_path), audio_(readWav(wav_path)), style_(style) {
  if (size.width < 16 || size.height < 16) throw std::invalid_argument("AudioSpectrumSource: size under 16 x 16");
  if (style_.bands < 1 || style_.bands > 256) throw std::invalid_argument("AudioSpectrumSource: bands must be in [1, 256]");
  if (style_.window < 64 || style_.window > (1 << 16))
    throw std::invalid_argument("AudioSpectrumSource: window must be in [64, 65536] samples");
  if (!(style_.min_hz > 0 && style_.max_hz > style_.min_hz))
    throw std::invalid_argument("AudioSpectrumSource: need 0 < min_hz < max_hz");
  if (!(style_.floor_db < 0)) throw std::invalid_argument("AudioSpectrumSource: floor_db must be < 0");
  const int n = style_.window;
  const double nyquist = audio_.sample_rate / 2.0;
  const double hi = std::min(style_.max_hz, nyquist);
  if (!(hi > style_.min_hz)) throw std::invalid_argument("AudioSpectrumSource: min_hz is above the file's Nyquist rate");
  for (int k = 0; k <= style_.bands; ++k) {
    const double f = style_.min_hz * std::pow(hi / style_.min_hz, static_cast<double>(k) / style_.bands);
    edges_.push_back(std::clamp(static_cast<int>(std::lround(f * n / audio_.sample_rate)), 1, n / 2));
  }
  for (int k = 1; k <= style_.bands; ++k) edges_[k] = std::max(edges_[k], edges_[k - 1] + 1);  // >= 1 bin per band
  hann_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) hann_[i] = static_cast<float>(0.5 - 0.5 * std::cos(2.0 * M_PI * i / (n - 1)));
  buf_.create(1, n, CV_32F);
  spec_.create(1, n, CV_32F);
  levels_.assign(static_cast<size_t>(style_.bands), 0.0f);
  frame_.create(size, CV_8UC3);
}

double AudioSpectrumSource::bandCentreHz(int k) const {
  return std::sqrt(static_cast<double>(edges_[k]) * edges_[k + 1]) * audio_.sample_rate / style_.window;
}

const cv::Mat& AudioSpectrumSource::frameAt(double t_s) {
  const int n = style_.window;
  const auto total = static_cast<int64_t>(audio_.samples.size());
  const auto centre = static_cast<int64_t>(std::llround(std::max(0.0, t_s) * audio_.sample_rate)) % total;
  float* b = buf_.ptr<float>();
  for (int i = 0; i < n; ++i) {
    const int64_t s = ((centre - n / 2 + i) % total + total) % total;  // looped
    b[i] = audio_.samples[static_cast<size_t>(s)] * hann_[static_cast<size_t>(i)];
  }
  cv::dft(buf_, spec_);  // CCS packed: re0, re1, im1, re2, im2, ...
  const float* s = spec_.ptr<float>();
  // A full-scale sine gives |X| = n/4 with a Hann window: that is 0 dB.
  const double ref = n / 4.0;
  for (int k = 0; k < style_.bands; ++k) {
    double peak = 0;
    for (int j = edges_[k]; j < edges_[k + 1]; ++j) {
      const double re = s[2 * j - 1], im = (2 * j < n) ? s[2 * j] : 0.0;
      peak = std::max(peak, std::hypot(re, im));
    }
    const double db = 20.0 * std::log10(std::max(peak / ref, 1e-9));
    levels_[static_cast<size_t>(k)] = static_cast<float>(std::clamp(1.0 - db / style_.floor_db, 0.0, 1.0));
  }
  // Draw: bars from the bottom, hue from red (bass) to blue (treble).
  frame_.setTo(cv::Scalar::all(0));  // unlit between the bars: only the bars are projected
  const int w = frame_.cols, h = frame_.rows;
  const double bw = static_cast<double>(w) / style_.bands;
  for (int k = 0; k < style_.bands; ++k) {
    const int x0 = static_cast<int>(k * bw) + 1, x1 = static_cast<int>((k + 1) * bw) - 1;
    const int top = h - 1 - static_cast<int>(levels_[static_cast<size_t>(k)] * (h - 4));
    const double u = static_cast<double>(k) / std::max(1, style_.bands - 1);
    const cv::Scalar colour(255.0 * u, 255.0 * (1.0 - std::abs(2.0 * u - 1.0)), 255.0 * (1.0 - u));
    if (x1 > x0) cv::rectangle(frame_, {x0, top}, {x1, h - 1}, colour, cv::FILLED);
  }
  return frame_;
}

std::string AudioSpectrumSource::describe() const {
  return fmt::format("audio spectrum {} ({:.2f} s at {} Hz, {} bands, looped)", path_, audio_.durationS(),
                     audio_.sample_rate, style_.bands);
}

}  // namespace stickies::content

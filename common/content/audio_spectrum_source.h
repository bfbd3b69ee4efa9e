#pragma once
// An audio visualiser as content: the spectrum of a WAV file at the content
// time (looped), as bars on log-spaced bands. The spectrum of the window
// centred at t (Hann, cv::dft) is a pure function of t, so the bars are in
// sync with the sound in any run, lock-step or real time.
#include <string>
#include <vector>

#include "content/content_source.h"
#include "content/wav_file.h"

namespace stickies::content {

struct SpectrumStyle {
  int bands = 24;             ///< bars
  int window = 2048;          ///< samples per FFT (a power of two is fastest)
  double min_hz = 60.0;       ///< lowest band edge
  double max_hz = 8000.0;     ///< highest band edge (capped at Nyquist)
  double floor_db = -60.0;    ///< level shown as an empty bar (0 dB: a full-scale sine)
};

class AudioSpectrumSource : public ContentSource {
 public:
  /// Reads `wav_path` (readWav: errors name the file). Throws
  /// std::invalid_argument for an unusable style.
  AudioSpectrumSource(const std::string& wav_path, cv::Size size, SpectrumStyle style = {});
  cv::Size size() const override { return frame_.size(); }
  const cv::Mat& frameAt(double t_s) override;
  std::string describe() const override;
  /// Band levels in [0, 1] of the last frameAt (for tests).
  const std::vector<float>& levels() const { return levels_; }
  /// Centre frequency of band k, Hz.
  double bandCentreHz(int k) const;

 private:
  std::string path_;
  WavAudio audio_;
  SpectrumStyle style_;
  std::vector<int> edges_;      ///< FFT bin edges of the bands, bands + 1
  std::vector<float> hann_;
  cv::Mat buf_, spec_;          ///< 1 x window float; its DFT (CCS packed)
  std::vector<float> levels_;
  cv::Mat frame_;
};

}  // namespace stickies::content

#pragma once
// Reads a RIFF/WAVE file of PCM samples (8, 16, 24 or 32 bit integer, or 32
// bit float; any channel count), mixed down to mono floats in [-1, 1]. Enough
// for what sox writes; errors name the file and what is wrong.
#include <string>
#include <vector>

namespace stickies::content {

struct WavAudio {
  int sample_rate = 0;          ///< Hz
  int channels = 0;             ///< in the file (the samples are mixed down)
  std::vector<float> samples;   ///< mono
  double durationS() const { return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0; }
};

/// Throws std::runtime_error "'PATH': ..." for a missing, truncated or
/// unsupported file.
WavAudio readWav(const std::string& path);

}  // namespace stickies::content

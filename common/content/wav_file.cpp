#include "content/wav_file.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace stickies::content {
namespace {

uint32_t le32(const unsigned char* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24); }
uint16_t le16(const unsigned char* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }

}  // namespace

WavAudio readWav(const std::string& path) {
  auto fail = [&](const std::string& why) { return std::runtime_error("audio file '" + path + "': " + why); };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fail("cannot open");
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() < 12 || std::memcmp(b.data(), "RIFF", 4) != 0 || std::memcmp(b.data() + 8, "WAVE", 4) != 0)
    throw fail("not a RIFF/WAVE file");
  int format = 0, channels = 0, bits = 0;
  uint32_t rate = 0;
  const unsigned char* data = nullptr;
  size_t data_bytes = 0;
  for (size_t pos = 12; pos + 8 <= b.size();) {
    const uint32_t len = le32(&b[pos + 4]);
    const unsigned char* body = &b[pos + 8];
    const size_t avail = b.size() - (pos + 8);
    if (std::memcmp(&b[pos], "fmt ", 4) == 0) {
      if (len < 16 || avail < 16) throw fail("truncated fmt chunk");
      format = le16(body);
      channels = le16(body + 2);
      rate = le32(body + 4);
      bits = le16(body + 14);
      if (format == 0xFFFE && len >= 26) format = le16(body + 24);  // WAVE_FORMAT_EXTENSIBLE: the sub-format
    } else if (std::memcmp(&b[pos], "data", 4) == 0) {
      data = body;
      data_bytes = std::min<size_t>(len, avail);
      break;
    }
    pos += 8 + len + (len & 1);
  }
  if (!format) throw fail("no fmt chunk");
  if (!data) throw fail("no data chunk");
  if (channels < 1 || rate == 0) throw fail("bad channel count or sample rate");
  const bool is_float = format == 3 && bits == 32;
  if (!(format == 1 && (bits == 8 || bits == 16 || bits == 24 || bits == 32)) && !is_float)
    throw fail("unsupported sample format " + std::to_string(format) + " with " + std::to_string(bits) +
               " bits (PCM 8/16/24/32 or float 32)");
  const size_t bytes = static_cast<size_t>(bits / 8);
  const size_t frames = data_bytes / (bytes * static_cast<size_t>(channels));
  if (frames == 0) throw fail("no samples");
  WavAudio a;
  a.sample_rate = static_cast<int>(rate);
  a.channels = channels;
  a.samples.resize(frames);
  for (size_t f = 0; f < frames; ++f) {
    double sum = 0;
    for (int c = 0; c < channels; ++c) {
      const unsigned char* p = data + (f * static_cast<size_t>(channels) + static_cast<size_t>(c)) * bytes;
      double v = 0;
      if (is_float) {
        float x;
        std::memcpy(&x, p, 4);
        v = x;
      } else if (bits == 8) {
        v = (p[0] - 128) / 128.0;
      } else if (bits == 16) {
        v = static_cast<int16_t>(le16(p)) / 32768.0;
      } else if (bits == 24) {
        const int32_t x = static_cast<int32_t>((p[0] << 8) | (p[1] << 16) | (static_cast<uint32_t>(p[2]) << 24)) >> 8;
        v = x / 8388608.0;
      } else {
        v = static_cast<int32_t>(le32(p)) / 2147483648.0;
      }
      sum += v;
    }
    a.samples[f] = static_cast<float>(sum / channels);
  }
  return a;
}

}  // namespace stickies::content

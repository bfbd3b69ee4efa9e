#include "content/bitplane_sequence.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace stickies::content {
namespace {

BinarySlot parseToken(const std::string& tok, size_t index) {
  auto fail = [&](const std::string& why) {
    return std::invalid_argument("sequence token " + std::to_string(index) + " '" + tok + "': " + why);
  };
  std::string head = tok;
  BinarySlot s;
  const size_t at = tok.find('@');
  if (at != std::string::npos) {
    head = tok.substr(0, at);
    const std::string lv = tok.substr(at + 1);
    size_t used = 0;
    try {
      s.light = std::stod(lv, &used);
    } catch (const std::exception&) {
      throw fail("light level is not a number");
    }
    if (used != lv.size() || !(s.light >= 0.0 && s.light <= 1.0)) throw fail("light level must be in [0, 1]");
  }
  if (head == "F") {
    s.kind = BinarySlot::Kind::kFiducial;
  } else if (head == "K") {
    s.kind = BinarySlot::Kind::kDark;
    s.light = 0.0;
  } else if (head.size() == 2 && (head[0] == 'R' || head[0] == 'G' || head[0] == 'B') && head[1] >= '0' &&
             head[1] <= '7') {
    s.kind = BinarySlot::Kind::kBitplane;
    s.channel = head[0] == 'B' ? 0 : head[0] == 'G' ? 1 : 2;
    s.bit = head[1] - '0';
  } else {
    throw fail("expected R0..R7, G0..G7, B0..B7, F or K (optionally @LIGHT)");
  }
  return s;
}

}  // namespace

BitplaneSequence BitplaneSequence::parse(const std::vector<std::string>& tokens) {
  if (tokens.empty()) throw std::invalid_argument("sequence: no binary frames");
  BitplaneSequence q;
  q.tokens_ = tokens;
  for (size_t i = 0; i < tokens.size(); ++i) q.slots_.push_back(parseToken(tokens[i], i));
  const double n = static_cast<double>(q.slots_.size());
  for (int c = 0; c < 3; ++c)
    for (int v = 0; v < 256; ++v) {
      double sum = 0;
      for (const BinarySlot& s : q.slots_)
        if (s.kind == BinarySlot::Kind::kBitplane && s.channel == c && ((v >> s.bit) & 1)) sum += s.light;
      q.lut_[static_cast<size_t>(c)][static_cast<size_t>(v)] = sum / n;
    }
  return q;
}

std::vector<std::string> BitplaneSequence::withFiducials(const std::vector<std::string>& content, int every) {
  if (every < 2) throw std::invalid_argument("sequence: fiducial every must be >= 2");
  std::vector<std::string> out;
  auto one_pass = [&] {
    int in_group = 0;
    for (const std::string& t : content) {
      out.push_back(t);
      if (++in_group == every - 1) {
        out.push_back("F");
        in_group = 0;
      }
    }
    if (in_group > 0) {
      while (in_group++ < every - 1) out.push_back("K");
      out.push_back("F");
    }
  };
  one_pass();
  if (std::count(out.begin(), out.end(), "F") % 2 != 0) one_pass();  // F/~F must pair up within a period
  return out;
}

BitplaneSequence BitplaneSequence::named(const std::string& name) {
  if (name == "paper4") {
    // 4 bits per channel with the light halved per bit below bit 6; bit 7 is
    // shown twice at full light (weights 2 : 1 : 0.5 : 0.25): every content
    // frame at full light or close, 15 content frames per 18, twice.
    const std::vector<std::string> half = {"R7", "G7", "B7", "R6", "G6", "B6", "R7", "G7", "B7",
                                           "R5@0.5", "G5@0.5", "B5@0.5", "R4@0.25", "G4@0.25", "B4@0.25"};
    std::vector<std::string> content = half;
    content.insert(content.end(), half.begin(), half.end());
    return parse(withFiducials(content, 6));
  }
  if (name == "bitplanes24") {
    // All 24 bitplanes, light 2^(bit-7): 8 bits per channel, the LSBs dim.
    std::vector<std::string> content;
    for (int bit = 7; bit >= 0; --bit)
      for (const char* ch : {"R", "G", "B"})
        content.push_back(std::string(ch) + std::to_string(bit) + "@" + std::to_string(std::ldexp(1.0, bit - 7)));
    return parse(withFiducials(content, 6));
  }
  throw std::invalid_argument("sequence: unknown name '" + name + "' (expected paper4, bitplanes24 or a token list)");
}

int BitplaneSequence::fiducialSlots() const {
  return static_cast<int>(std::count_if(slots_.begin(), slots_.end(),
                                        [](const BinarySlot& s) { return s.kind == BinarySlot::Kind::kFiducial; }));
}

bool BitplaneSequence::fiducialEvery(int every) const {
  if (every < 1 || size() % every != 0) return false;
  for (int i = 0; i < size(); ++i)
    if ((slots_[static_cast<size_t>(i)].kind == BinarySlot::Kind::kFiducial) != (i % every == every - 1)) return false;
  return true;
}

int BitplaneSequence::levels(int channel) const {
  std::set<double> seen(lut_[static_cast<size_t>(channel)].begin(), lut_[static_cast<size_t>(channel)].end());
  return static_cast<int>(seen.size());
}

double BitplaneSequence::fiducialAverage(bool lit_f, bool lit_not_f, long first) const {
  double sum = 0;
  long k = first;
  for (const BinarySlot& s : slots_) {
    if (s.kind != BinarySlot::Kind::kFiducial) continue;
    const bool is_f = (k++ % 2) == 0;
    if (is_f ? lit_f : lit_not_f) sum += s.light;
  }
  return sum / static_cast<double>(slots_.size());
}

void BitplaneSequence::binaryFrame(int i, const cv::Mat& content_bgr, const cv::Mat& fiducial_f,
                                   const cv::Mat& fiducial_not_f, long fiducial_index, cv::Mat& out) const {
  CV_Assert(i >= 0 && i < size() && content_bgr.type() == CV_8UC3);
  const BinarySlot& s = slots_[static_cast<size_t>(i)];
  out.create(content_bgr.size(), CV_32FC3);
  out.setTo(cv::Scalar::all(0));
  if (s.kind == BinarySlot::Kind::kBitplane) {
    for (int y = 0; y < content_bgr.rows; ++y) {
      const cv::Vec3b* src = content_bgr.ptr<cv::Vec3b>(y);
      cv::Vec3f* dst = out.ptr<cv::Vec3f>(y);
      for (int x = 0; x < content_bgr.cols; ++x)
        if ((src[x][s.channel] >> s.bit) & 1) dst[x][s.channel] = static_cast<float>(s.light);
    }
  } else if (s.kind == BinarySlot::Kind::kFiducial) {
    const cv::Mat& f = (fiducial_index % 2 == 0) ? fiducial_f : fiducial_not_f;
    CV_Assert(f.type() == CV_8UC1 && f.size() == content_bgr.size());
    out.setTo(cv::Scalar::all(s.light), f > 0);
  }
}

void bitplane(const cv::Mat& bgr, int channel, int bit, cv::Mat& out) {
  CV_Assert(bgr.type() == CV_8UC3 && channel >= 0 && channel < 3 && bit >= 0 && bit < 8);
  out.create(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* s = bgr.ptr<cv::Vec3b>(y);
    uint8_t* d = out.ptr<uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) d[x] = ((s[x][channel] >> bit) & 1) ? 255 : 0;
  }
}

}  // namespace stickies::content

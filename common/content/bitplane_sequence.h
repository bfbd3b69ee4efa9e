#pragma once
// The projector's binary frame sequence as data (DESIGN section 4): which
// binary frame shows which bitplane of the 24-bit content, with which light
// level, and where the fiducial slots (F / ~F) are. One period of the
// sequence shows one content frame; it repeats at binary_fps / size().
//
// Tokens (config `projector.content.sequence`, one per binary frame):
//   R7, G0, B4 ...   bitplane of a channel (bit 7 = MSB), light level 1
//   R5@0.5           the same with the light source at 0.5 (the paper's
//                    light modulation: fewer frames for more bits)
//   F                a fiducial slot: F and ~F alternate over the fiducial
//                    slots (counted over the whole run, not per period)
//   F@0.4            a fiducial slot with the light at 0.4
//   K                a dark frame (light off)
// Named sequences: "paper4" (our reading of the paper's 4-bit colour
// sequence, 36 frames, F/~F every 6th), "bitplanes24" (all 24 bitplanes with
// binary-weighted light, 60 frames), "grey" is not a sequence (rig_sim's
// single-channel path without bitplanes).
//
// What a person sees is the time average over a period: per channel
// channelLight(c, v) of the full light for content value v, plus the
// fiducial slots' light over the fiducial quad. With an even number of
// fiducial slots per period F and ~F add up to a uniform level there
// (fiducialAverage).
#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace stickies::content {

struct BinarySlot {
  enum class Kind { kBitplane, kFiducial, kDark };
  Kind kind = Kind::kDark;
  int channel = 0;     ///< kBitplane: 0 = B, 1 = G, 2 = R (OpenCV's BGR order)
  int bit = 7;         ///< kBitplane: 7 = MSB
  double light = 1.0;  ///< light source level during this frame, [0, 1]
};

class BitplaneSequence {
 public:
  /// Parses tokens; throws std::invalid_argument naming the bad token and its index.
  static BitplaneSequence parse(const std::vector<std::string>& tokens);
  /// "paper4" or "bitplanes24"; throws std::invalid_argument for another name.
  static BitplaneSequence named(const std::string& name);
  /// The content tokens with a fiducial slot after every (every - 1) of them
  /// (so every `every`-th binary frame is a fiducial), the last group padded
  /// with K, repeated once more if the fiducial count would be odd.
  static std::vector<std::string> withFiducials(const std::vector<std::string>& content, int every);

  const std::vector<BinarySlot>& slots() const { return slots_; }
  int size() const { return static_cast<int>(slots_.size()); }
  const std::vector<std::string>& tokens() const { return tokens_; }
  int fiducialSlots() const;
  /// Every fiducial slot sits at index k * every + every - 1 and there are
  /// size() / every of them (rig_sim's camera is triggered on exactly those).
  bool fiducialEvery(int every) const;

  /// Time-averaged light of channel c for content value v, in [0, 1] of the
  /// light source fully on in every binary frame.
  double channelLight(int channel, int v) const { return lut_[static_cast<size_t>(channel)][static_cast<size_t>(v)]; }
  /// Distinct values channelLight(c, .) takes over v = 0..255 (16: 4-bit).
  int levels(int channel) const;
  /// channelLight(c, 255): the brightest the content can be in that channel.
  double peakLight(int channel) const { return channelLight(channel, 255); }
  /// Average light of the fiducial slots at a pixel lit by F (`lit_f`) and
  /// by ~F (`lit_not_f`) over one period, fiducial slots numbered from
  /// `first_fiducial_index` (F at even indices).
  double fiducialAverage(bool lit_f, bool lit_not_f, long first_fiducial_index = 0) const;

  /// Binary frame i (0 <= i < size()) as the light per channel it puts out:
  /// CV_32FC3 of the content's size, values light * bit in {0, light}; a
  /// fiducial slot shows `fiducial_f` / `fiducial_not_f` (CV_8UC1, same
  /// size, > 0 = lit) on all channels (white light). For tests and for
  /// showing the sequence; the observer view uses the averages above.
  void binaryFrame(int i, const cv::Mat& content_bgr, const cv::Mat& fiducial_f, const cv::Mat& fiducial_not_f,
                   long fiducial_index, cv::Mat& out) const;

 private:
  std::vector<BinarySlot> slots_;
  std::vector<std::string> tokens_;
  std::array<std::array<double, 256>, 3> lut_{};
};

/// Bitplane `bit` of channel `channel` of a CV_8UC3 image: CV_8UC1, 255 where set.
void bitplane(const cv::Mat& bgr, int channel, int bit, cv::Mat& out);

}  // namespace stickies::content

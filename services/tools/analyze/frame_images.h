#pragma once
// Pixels of the bulk channels for the analysis: the observer view
// (STICKIES_OBSERVER -> observer video + snapshots) and the recorded camera
// frames (STICKIES_FRAME_RECORD -> snapshots with the tracked and true quads
// drawn). Memory is bounded: a pool keeps the frames whose seq is a multiple
// of a stride that doubles when the pool is full, so what is kept depends
// only on the set of seqs received, not on their order or timing.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace stickies {
class frame_t;
}

namespace stickies::analyze {

/// A Mono8 (or BGR8) image from a frame_t with TRANSPORT_INLINE pixels,
/// placed at its roi_* in a full-size image; empty when the message does not
/// carry consistent inline pixels (then `why` says why).
cv::Mat inlineImage(const frame_t& f, std::string* why = nullptr);

template <typename T>
class StridePool {
 public:
  explicit StridePool(size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}
  void add(int64_t seq, T value) {
    if (seq % stride_ != 0 || items_.count(seq)) return;
    items_.emplace(seq, std::move(value));
    while (items_.size() > capacity_) {
      stride_ *= 2;
      for (auto it = items_.begin(); it != items_.end();) it = (it->first % stride_ != 0) ? items_.erase(it) : ++it;
    }
  }
  const std::map<int64_t, T>& items() const { return items_; }
  int64_t stride() const { return stride_; }

 private:
  size_t capacity_;
  int64_t stride_ = 1;
  std::map<int64_t, T> items_;
};

struct ObserverFrame {
  int64_t sim_time_us = -1;
  std::vector<uint8_t> jpeg;
};

class FrameImages {
 public:
  FrameImages(int max_video_frames, int snapshot_pool);
  void addObserver(int64_t seq, int64_t sim_time_us, const cv::Mat& img);
  void addCamera(int64_t seq, const cv::Mat& img);

  struct Quads {
    bool surface = false, fiducial = false, truth = false;
    double surface_px[4][2]{}, fiducial_px[4][2]{}, truth_px[4][2]{};
  };
  /// `prefer(seq)`: snapshots are taken among the preferred seqs when there
  /// are any (the tracking phase). `quads(seq)` gives what to draw.
  /// Returns the files written (names relative to dir).
  std::vector<std::string> write(const std::filesystem::path& dir, int snapshots,
                                 const std::function<bool(int64_t)>& prefer,
                                 const std::function<Quads(int64_t)>& quads) const;

  size_t observerFrames() const { return observer_count_; }
  size_t cameraFrames() const { return camera_count_; }

 private:
  StridePool<ObserverFrame> video_;
  StridePool<cv::Mat> observer_snap_;
  StridePool<cv::Mat> camera_snap_;
  size_t observer_count_ = 0, camera_count_ = 0;
};

}  // namespace stickies::analyze

#pragma once
// A video file as content, looped. The whole file is decoded once at start
// (resized to the content size) and kept in memory: frameAt(t) is then a
// lookup by time, the same picture for the same t whatever the caller's
// speed (lock-step runs stay deterministic; seeking a VideoCapture is slow
// and not frame-exact for every codec). max_frames bounds the memory:
// 512 x 512 are 236 MB; the apps use 256 x 256, 10 s at 24 fps: 47 MB).
#include <string>
#include <vector>

#include "content/content_source.h"

namespace stickies::content {

class VideoFileSource : public ContentSource {
 public:
  /// Throws std::runtime_error naming the file when it cannot be opened or
  /// holds no frame. `size` empty: the file's frame size. `fps` <= 0: the
  /// file's own rate (30 when the file does not say).
  VideoFileSource(const std::string& path, cv::Size size, int max_frames = 300, double fps = 0.0);
  cv::Size size() const override { return size_; }
  const cv::Mat& frameAt(double t_s) override;
  std::string describe() const override;
  int frameCount() const { return static_cast<int>(frames_.size()); }
  double fps() const { return fps_; }
  /// The index frameAt(t_s) shows: floor(t fps) modulo the frame count.
  int indexAt(double t_s) const;

 private:
  std::string path_;
  cv::Size size_;
  double fps_ = 30.0;
  std::vector<cv::Mat> frames_;
};

}  // namespace stickies::content

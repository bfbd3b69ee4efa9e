#include "content/video_file_source.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <spdlog/fmt/fmt.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace stickies::content {

VideoFileSource::VideoFileSource(const std::string& path, cv::Size size, int max_frames, double fps)
    : path_(path), size_(size) {
  if (max_frames < 1) throw std::invalid_argument("VideoFileSource: max_frames must be >= 1");
  // A missing file in one line (VideoCapture would add its backends' warnings).
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("cannot open content video '" + path + "' (no such file)");
  cv::VideoCapture cap(path);
  if (!cap.isOpened()) throw std::runtime_error("cannot open content video '" + path + "'");
  const double file_fps = cap.get(cv::CAP_PROP_FPS);
  fps_ = fps > 0 ? fps : (file_fps > 0 && std::isfinite(file_fps) ? file_fps : 30.0);
  cv::Mat f;
  while (static_cast<int>(frames_.size()) < max_frames && cap.read(f) && !f.empty()) {
    if (size_.empty()) size_ = f.size();
    cv::Mat g;
    if (f.type() == CV_8UC1) cv::cvtColor(f, f, cv::COLOR_GRAY2BGR);
    if (f.size() != size_) {
      cv::resize(f, g, size_, 0, 0, cv::INTER_AREA);
    } else {
      g = f.clone();
    }
    frames_.push_back(g);
  }
  if (frames_.empty()) throw std::runtime_error("content video '" + path + "' has no frame OpenCV can decode");
}

int VideoFileSource::indexAt(double t_s) const {
  const auto n = static_cast<int64_t>(frames_.size());
  const auto k = static_cast<int64_t>(std::floor(std::max(0.0, t_s) * fps_ + 1e-9));
  return static_cast<int>(k % n);
}

const cv::Mat& VideoFileSource::frameAt(double t_s) { return frames_[static_cast<size_t>(indexAt(t_s))]; }

std::string VideoFileSource::describe() const {
  return fmt::format("video {} ({} frames at {:.3g} fps, looped)", path_, frames_.size(), fps_);
}

}  // namespace stickies::content

#pragma once
// A still image as content (a test card when no file is given).
#include <string>

#include "content/content_source.h"

namespace stickies::content {

class ImageSource : public ContentSource {
 public:
  /// Loads `path` in colour, resized to `size` when `size` is not empty (the
  /// file's own size otherwise). An empty path: rig::makeTestCard(size).
  /// Throws std::runtime_error naming the file when it cannot be read.
  ImageSource(const std::string& path, cv::Size size);
  /// An image already in memory (CV_8UC1 or CV_8UC3).
  explicit ImageSource(const cv::Mat& image);
  cv::Size size() const override { return image_.size(); }
  const cv::Mat& frameAt(double) override { return image_; }
  std::string describe() const override { return "image " + (path_.empty() ? std::string("(test card)") : path_); }

 private:
  std::string path_;
  cv::Mat image_;
};

}  // namespace stickies::content

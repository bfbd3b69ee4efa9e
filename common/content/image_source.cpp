#include "content/image_source.h"

#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rig/content.h"

namespace stickies::content {
namespace {

cv::Mat toBgr(const cv::Mat& m) {
  if (m.type() == CV_8UC3) return m.clone();
  if (m.type() != CV_8UC1) throw std::invalid_argument("ImageSource: expected CV_8UC1 or CV_8UC3");
  cv::Mat c;
  cv::cvtColor(m, c, cv::COLOR_GRAY2BGR);
  return c;
}

}  // namespace

ImageSource::ImageSource(const std::string& path, cv::Size size) : path_(path) {
  if (path.empty()) {
    image_ = toBgr(rig::makeTestCard(size));
    return;
  }
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("cannot read content image '" + path + "' (no such file)");
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error("cannot read content image '" + path + "'");
  if (!size.empty() && m.size() != size) cv::resize(m, m, size, 0, 0, cv::INTER_AREA);
  image_ = m;
}

ImageSource::ImageSource(const cv::Mat& image) : image_(toBgr(image)) {
  if (image_.empty()) throw std::invalid_argument("ImageSource: empty image");
}

}  // namespace stickies::content

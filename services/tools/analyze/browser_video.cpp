#include "browser_video.h"

#include <unistd.h>

#include <spdlog/spdlog.h>

namespace stickies::analyze {
namespace fs = std::filesystem;

const std::vector<VideoFormat>& videoFormats() {
  static const std::vector<VideoFormat> formats = {
      {"H.264 (avc1)", cv::VideoWriter::fourcc('a', 'v', 'c', '1'), ".mp4"},
      {"MPEG-4 part 2 (mp4v; not played by most browsers)", cv::VideoWriter::fourcc('m', 'p', '4', 'v'), ".mp4"},
      {"Motion JPEG (MJPG)", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), ".avi"},
  };
  return formats;
}

namespace {

bool writesOneFrame(const VideoFormat& f) {
  std::error_code ec;
  const fs::path p = fs::temp_directory_path(ec) / ("stickies-video-probe-" + std::to_string(::getpid()) + f.extension);
  bool ok = false;
  {
    cv::VideoWriter vw(p.string(), f.fourcc, 30.0, cv::Size(64, 64), true);
    if (vw.isOpened()) {
      vw.write(cv::Mat(64, 64, CV_8UC3, cv::Scalar(128, 64, 32)));
      vw.release();
      ok = fs::file_size(p, ec) > 0 && !ec;
    }
  }
  fs::remove(p, ec);
  return ok;
}

}  // namespace

const VideoFormat& browserVideoFormat() {
  static const VideoFormat& chosen = [] () -> const VideoFormat& {
    for (const VideoFormat& f : videoFormats()) {
      if (writesOneFrame(f)) {
        spdlog::info("observer video: {}", f.label);
        return f;
      }
      spdlog::info("observer video: this OpenCV build cannot write {}", f.label);
    }
    return videoFormats().back();
  }();
  return chosen;
}

std::string openBrowserVideo(cv::VideoWriter& vw, const fs::path& dir, const std::string& stem, double fps,
                             cv::Size size) {
  const VideoFormat& first = browserVideoFormat();
  bool reached = false;
  for (const VideoFormat& f : videoFormats()) {
    reached = reached || &f == &first;
    if (!reached) continue;
    const std::string name = stem + f.extension;
    if (vw.open((dir / name).string(), f.fourcc, fps, size, true)) return name;
  }
  return "";
}

}  // namespace stickies::analyze

#pragma once
// Observer videos that play in a browser: H.264 ("avc1") in MP4 where this
// OpenCV build's video backend can encode it, else MPEG-4 part 2 ("mp4v") in
// MP4 (plays in VLC, not in most browsers), else Motion JPEG in AVI. The
// choice is probed once per process, by writing a one-frame file to the
// temporary folder, and logged once.
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

namespace stickies::analyze {

struct VideoFormat {
  std::string label;      ///< "H.264 (avc1)", for the log
  int fourcc = 0;
  std::string extension;  ///< ".mp4" / ".avi"
};

/// In order of preference: avc1 .mp4, mp4v .mp4, MJPG .avi.
const std::vector<VideoFormat>& videoFormats();
/// The first of videoFormats() this build writes (probed once); the last
/// one when none could be probed.
const VideoFormat& browserVideoFormat();
/// Opens `vw` at dir/(stem + extension) with browserVideoFormat(), or the
/// next formats if that one does not open at this size; the file name, ""
/// when none opens.
std::string openBrowserVideo(cv::VideoWriter& vw, const std::filesystem::path& dir, const std::string& stem,
                             double fps, cv::Size size);

}  // namespace stickies::analyze

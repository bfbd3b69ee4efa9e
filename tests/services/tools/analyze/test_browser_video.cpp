// The observer video's format (services/tools/analyze/browser_video.h):
// H.264 where this OpenCV can write it, else the next format, and the file
// written is in the format the probe chose.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <opencv2/videoio.hpp>

#include "browser_video.h"

namespace stickies::analyze {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

std::string fourccText(int c) {
  return {static_cast<char>(c & 0xff), static_cast<char>((c >> 8) & 0xff), static_cast<char>((c >> 16) & 0xff),
          static_cast<char>((c >> 24) & 0xff)};
}

TEST(BrowserVideo, TheProbedFormatIsTheFirstThatWritesAndTheFileIsInIt) {
  const fs::path dir = fs::temp_directory_path() / ("stickies-browser-video-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const VideoFormat& f = browserVideoFormat();
  EXPECT_EQ(&f, &browserVideoFormat());  // probed once
  // Every format before the chosen one really cannot be written here.
  for (const VideoFormat& earlier : videoFormats()) {
    if (&earlier == &f) break;
    cv::VideoWriter vw((dir / ("earlier" + earlier.extension)).string(), earlier.fourcc, 30, cv::Size(64, 64), true);
    EXPECT_FALSE(vw.isOpened()) << earlier.label << " opens, but the probe chose " << f.label;
  }
  cv::VideoWriter vw;
  const std::string name = openBrowserVideo(vw, dir, "observer", 25.0, cv::Size(96, 64));
  ASSERT_TRUE(vw.isOpened());
  EXPECT_EQ(name, "observer" + f.extension);
  for (int i = 0; i < 10; ++i) vw.write(cv::Mat(64, 96, CV_8UC3, cv::Scalar(20 * i, 100, 200 - 10 * i)));
  vw.release();
  // The container names the codec: avc1 / mp4v in the MP4's sample entry, MJPG in the AVI's header.
  EXPECT_NE(slurp(dir / name).find(fourccText(f.fourcc)), std::string::npos) << name << " is not " << f.label;
  cv::VideoCapture cap((dir / name).string());
  ASSERT_TRUE(cap.isOpened());
  int frames = 0;
  for (cv::Mat m; cap.read(m);) ++frames;
  EXPECT_EQ(frames, 10);
  std::printf("observer video format here: %s\n", f.label.c_str());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stickies::analyze

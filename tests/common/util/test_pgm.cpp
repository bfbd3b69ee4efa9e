// writePgm (common/util/pgm.h): what the surface tracker's init-frame dump
// writes must read back bit-exact, and bad input must say so.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "util/pgm.h"

namespace stickies {
namespace {

std::filesystem::path tempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("stickies-pgm-" + std::to_string(::getpid()) + "-" + name);
}

TEST(Pgm, RoiWithStrideReadsBackBitExact) {
  cv::Mat big(61, 97, CV_8UC1);
  cv::RNG rng(15);
  rng.fill(big, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat roi = big(cv::Rect(3, 5, 41, 29));  // rows are not contiguous
  ASSERT_FALSE(roi.isContinuous());
  const auto path = tempFile("roi.pgm");
  writePgm(path.string(), roi);
  const cv::Mat back = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  std::filesystem::remove(path);
  ASSERT_EQ(back.type(), CV_8UC1);
  ASSERT_EQ(back.size(), roi.size());
  EXPECT_EQ(cv::norm(back, roi, cv::NORM_INF), 0.0);
}

TEST(Pgm, RefusesWhatIsNotEightBitGrey) {
  const auto path = tempFile("bad.pgm");
  EXPECT_THROW(writePgm(path.string(), cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(1))), std::runtime_error);
  EXPECT_THROW(writePgm(path.string(), cv::Mat(4, 4, CV_32FC1, cv::Scalar::all(1))), std::runtime_error);
  EXPECT_THROW(writePgm(path.string(), cv::Mat()), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Pgm, AnUnwritablePathNamesThePath) {
  const std::string path = "/nonexistent-dir-stickies/x.pgm";
  try {
    writePgm(path, cv::Mat(2, 2, CV_8UC1, cv::Scalar::all(7)));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stickies

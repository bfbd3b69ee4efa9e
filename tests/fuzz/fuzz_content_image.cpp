// Content and texture image files: common/rig/content.h loadContent (the
// projector's projector.content.image) and common/rig/plane.h
// loadReflectance (the sheet's rig.plane.texture): any bytes as the file,
// plus a missing file and a directory. Invariants: the only failure is
// std::runtime_error naming the file; an accepted content image is a
// non-empty CV_8UC1, an accepted texture a non-empty float image in [0, 1].
// OPENCV_IO_MAX_IMAGE_PIXELS is lowered to 2^22 (below) so that a small file
// promising a 30000 x 30000 image costs milliseconds, not gigabytes (the
// services keep OpenCV's default, 2^30: docs/fuzzing.md).
#include "fuzz_file.h"
#include "fuzz_support.h"
#include "rig/content.h"
#include "rig/plane.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace {
// OpenCV reads the limit in a static initialiser of libopencv_imgcodecs,
// which runs before this binary's own: a setenv here comes too late (the
// libFuzzer + ASan run timed out on "P5 9999 99999", a 2 GB image from a
// 20-byte file). So without the variable the binary sets it and runs itself
// again, with the same arguments (/proc/self/cmdline).
constexpr const char* kPixels = "4194304";
const bool kPixelLimit = [] {
  const char* v = std::getenv("OPENCV_IO_MAX_IMAGE_PIXELS");
  if (v && std::string(v) == kPixels) return true;
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> args;
  for (std::string a; std::getline(in, a, '\0');) args.push_back(a);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  setenv("OPENCV_IO_MAX_IMAGE_PIXELS", kPixels, 1);
  if (!args.empty()) execv("/proc/self/exe", argv.data());
  std::fprintf(stderr, "fuzz_content_image: cannot run itself again with OPENCV_IO_MAX_IMAGE_PIXELS=%s\n", kPixels);
  std::abort();
}();
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stickies;
  (void)kPixelLimit;
  static fuzz::InputFile file;
  std::string path;
  if (size == 1 && data[0] == 'M') path = "/nonexistent/stk_fz_content.png";
  else if (size == 1 && data[0] == 'D') path = "/proc";
  else path = file.write(data, size);
  try {
    const cv::Mat m = rig::loadContent(path, cv::Size(64, 48));
    FUZZ_CHECK(!m.empty() && m.type() == CV_8UC1);
  } catch (const std::runtime_error& e) {
    FUZZ_CHECK(std::string(e.what()).find(path) != std::string::npos);
  }
  try {
    const cv::Mat t = rig::loadReflectance(path);
    FUZZ_CHECK(!t.empty() && t.depth() == CV_32F);
    double lo = 0, hi = 0;
    cv::minMaxLoc(t.reshape(1), &lo, &hi);
    FUZZ_CHECK(lo >= 0.0 && hi <= 1.0);
  } catch (const std::runtime_error& e) {
    FUZZ_CHECK(std::string(e.what()).find(path) != std::string::npos);
  }
  return 0;
}

std::vector<std::string> stickies::fuzz::seeds() {
  std::vector<std::string> s;
  cv::Mat img(6, 8, CV_8UC1);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<uint8_t>(y, x) = static_cast<uint8_t>(x * 30 + y * 7);
  cv::Mat colour;
  cv::merge(std::vector<cv::Mat>{img, img, img}, colour);
  for (const char* ext : {".png", ".jpg", ".bmp", ".pgm", ".tiff"}) {
    std::vector<uint8_t> buf;
    if (cv::imencode(ext, std::string(ext) == ".pgm" ? img : colour, buf)) s.emplace_back(buf.begin(), buf.end());
  }
  s.push_back("");
  s.push_back("M");
  s.push_back("D");
  s.push_back("P5\n99999 99999\n255\n");  // a header that promises far more than the file holds
  s.push_back("P5\n9999 99999\n2255\n");  // 1e9 16-bit pixels: under 2^30, refused only by the lowered limit
  std::string dicom = "P5";  // libgdcm aborted on this malformed DICOM (libFuzzer): refused before imread
  dicom.resize(124, '\0');
  s.push_back(dicom + "T\n3cDICM");
  return s;
}

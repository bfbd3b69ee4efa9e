#include "util/pgm.h"

#include <cstdio>
#include <memory>
#include <stdexcept>

namespace stickies {

void writePgm(const std::string& path, const cv::Mat& img) {
  if (img.empty() || img.type() != CV_8UC1)
    throw std::runtime_error(path + ": writePgm needs a non-empty 8-bit grey image");
  const std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  bool ok = std::fprintf(f.get(), "P5\n%d %d\n255\n", img.cols, img.rows) > 0;
  for (int y = 0; ok && y < img.rows; ++y)
    ok = std::fwrite(img.ptr(y), 1, static_cast<size_t>(img.cols), f.get()) == static_cast<size_t>(img.cols);
  if (!ok || std::fflush(f.get()) != 0) throw std::runtime_error(path + ": write failed");
}

}  // namespace stickies

#include "tracking/init_warm_up.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace stickies {

bool warmUpInitialiser(const InitConfig& cfg, int width, int height) {
  if (width < 64 || height < 64) return false;
  cv::Mat noise(height, width, CV_8UC1), texture;
  cv::RNG rng(1);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(noise, texture, cv::Size(0, 0), 2.0);
  InitFrames f;
  texture.convertTo(f.white, CV_8UC1, 0.5, 100.0);  // lit: 100-228
  texture.convertTo(f.black, CV_8UC1, 0.1, 10.0);   // the projector dark: 10-36
  // The marker where the projector draws it: its white cells lit, the rest dark.
  const double half = 0.2 * std::min(width, height), cx = 0.5 * width, cy = 0.5 * height;
  const Quad marker = {Vec2(cx - half, cy - half), Vec2(cx + half, cy - half), Vec2(cx + half, cy + half),
                       Vec2(cx - half, cy + half)};
  for (const bool inverted : {false, true}) {
    cv::Mat lit = cv::Mat::zeros(height, width, CV_8UC1);
    if (!renderArucoInto(lit, marker, cfg.marker, inverted)) return false;
    cv::Mat& out = inverted ? f.aruco_inv : f.aruco;
    out = f.black.clone();
    f.white.copyTo(out, lit);
  }
  return initialise(f, marker, cfg).ok();
}

}  // namespace stickies

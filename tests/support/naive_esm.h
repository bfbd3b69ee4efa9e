#pragma once
// A straightforward scalar ESM, written the textbook way: warp the whole
// template grid, finite-difference the warped patch, double-precision
// normal equations with Eigen per pixel. It is the in-house reference the
// optimised engine is measured against (BM_PlainEsmScalar) and is tested to
// converge like it.
#include <opencv2/core.hpp>

#include "geometry/homography.h"

namespace stickies::testing {

/// Tracks template `tpl` (CV_32FC1, n x n over the quad) in `image`
/// (CV_8UC1) from `start` for exactly `iterations` iterations; returns the
/// final corners. `warped` (n x n CV_32FC1) and `valid` (n x n CV_8UC1) are
/// caller-provided buffers (no allocation inside).
Quad naiveEsm(const cv::Mat& tpl, const cv::Mat& image, const Quad& start, int iterations, cv::Mat& warped,
              cv::Mat& valid);

}  // namespace stickies::testing

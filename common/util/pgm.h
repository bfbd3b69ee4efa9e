#pragma once
// Binary PGM (P5) writing for 8-bit grey images: what the pipeline services
// need to dump a frame for debugging, without OpenCV's imgcodecs. imgcodecs
// pulls in GDAL and ~120 shared libraries, which a restarted tracker would
// load before it can track again (docs/startup.md). Any image viewer and
// cv::imread read the files back.
#include <string>

#include <opencv2/core.hpp>

namespace stickies {

/// Writes `img` (CV_8UC1, any stride) to `path`. Throws std::runtime_error
/// naming the path when the image is not 8-bit grey or the file cannot be
/// written completely.
void writePgm(const std::string& path, const cv::Mat& img);

}  // namespace stickies

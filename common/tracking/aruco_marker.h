#pragma once
// The one place that talks to OpenCV's ArUco code. Debian 12 ships OpenCV
// 4.6 with the contrib API (cv::aruco::detectMarkers, drawMarker); OpenCV 4.7+
// (Debian 13: 4.10) moved it to objdetect as cv::aruco::ArucoDetector and
// generateImageMarker. aruco_marker.cpp has both behind a version guard
// (only the 4.6 path is compiled and tested here).
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "geometry/quad.h"

namespace stickies {

struct ArucoSpec {
  std::string dictionary = "DICT_4X4_50";  ///< any cv::aruco::PREDEFINED_DICTIONARY_NAME
  int marker_id = 0;
};

/// True when `name` is a dictionary this build knows.
bool isKnownArucoDictionary(const std::string& name);

/// Marker image, side x side px, CV_8UC1 (black border, 255 = white).
/// nullopt for an unknown dictionary or an id outside it.
std::optional<cv::Mat> arucoMarkerImage(const ArucoSpec& spec, int side);

/// Renders the marker (or its inverse) onto `corners` in `out` (CV_8UC1),
/// marker top-left at corners[0]. Pixels outside the quad are left as they are.
bool renderArucoInto(cv::Mat& out, const Quad& corners, const ArucoSpec& spec, bool inverted);

/// Detects the marker of `spec` in a binary image (CV_8UC1). Corners in the
/// marker's own order (top-left, top-right, bottom-right, bottom-left of the
/// marker image) with sub-pixel refinement. nullopt when it is not found.
std::optional<Quad> detectAruco(const cv::Mat& binary, const ArucoSpec& spec);

}  // namespace stickies

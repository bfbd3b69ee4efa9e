#include "tracking/aruco_marker.h"

#include <map>

#include <opencv2/core/version.hpp>
#include <opencv2/imgproc.hpp>
// OpenCV 4.7 moved ArUco into objdetect (cv::aruco::ArucoDetector, a
// Dictionary by value); 4.6 has the contrib module's free functions on a
// Ptr<Dictionary>. STICKIES_NEW_ARUCO picks the API; both paths do the same.
#if CV_VERSION_MAJOR > 4 || (CV_VERSION_MAJOR == 4 && CV_VERSION_MINOR >= 7)
#define STICKIES_NEW_ARUCO 1
#include <opencv2/objdetect/aruco_detector.hpp>
#else
#define STICKIES_NEW_ARUCO 0
#include <opencv2/aruco.hpp>
#endif

#include "geometry/homography.h"

namespace stickies {
namespace {

const std::map<std::string, int>& dictionaries() {
  static const std::map<std::string, int> d = {
      {"DICT_4X4_50", cv::aruco::DICT_4X4_50},       {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
      {"DICT_4X4_250", cv::aruco::DICT_4X4_250},     {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
      {"DICT_5X5_50", cv::aruco::DICT_5X5_50},       {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
      {"DICT_6X6_50", cv::aruco::DICT_6X6_50},       {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
      {"DICT_7X7_50", cv::aruco::DICT_7X7_50},       {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
  };
  return d;
}

/// The spec's dictionary, when it names one and holds its marker id.
std::optional<cv::aruco::Dictionary> dictionaryFor(const ArucoSpec& spec) {
  const auto it = dictionaries().find(spec.dictionary);
  if (it == dictionaries().end()) return std::nullopt;
#if STICKIES_NEW_ARUCO
  cv::aruco::Dictionary dict = cv::aruco::getPredefinedDictionary(it->second);
#else
  cv::aruco::Dictionary dict = *cv::aruco::getPredefinedDictionary(it->second);
#endif
  if (spec.marker_id < 0 || spec.marker_id >= dict.bytesList.rows) return std::nullopt;
  return dict;
}

}  // namespace

bool isKnownArucoDictionary(const std::string& name) { return dictionaries().count(name) > 0; }

std::optional<cv::Mat> arucoMarkerImage(const ArucoSpec& spec, int side) {
  const auto dict = dictionaryFor(spec);
  if (!dict || side < dict->markerSize + 2) return std::nullopt;
  cv::Mat img;
#if STICKIES_NEW_ARUCO
  cv::aruco::generateImageMarker(*dict, spec.marker_id, side, img, 1);
#else
  cv::aruco::drawMarker(cv::makePtr<cv::aruco::Dictionary>(*dict), spec.marker_id, side, img, 1);
#endif
  return img;
}

bool renderArucoInto(cv::Mat& out, const Quad& corners, const ArucoSpec& spec, bool inverted) {
  if (out.empty() || out.type() != CV_8UC1) return false;
  const auto dict = dictionaryFor(spec);
  if (!dict) return false;
  const int cells = dict->markerSize + 2;
  // Draw at one pixel per cell and sample with nearest neighbour: the cell
  // edges land exactly on the quad, whatever its size.
  auto marker = arucoMarkerImage(spec, cells);
  if (!marker) return false;
  if (inverted) cv::bitwise_not(*marker, *marker);
  const auto H = homographyFrom4(unitSquare(), corners);
  const auto Hinv = homographyFrom4(corners, unitSquare());
  if (!H || !Hinv) return false;
  const PixelBox box = pixelBox(corners, out.cols, out.rows);
  const int ix0 = box.x0, iy0 = box.y0, ix1 = box.x1, iy1 = box.y1;
  for (int y = iy0; y <= iy1; ++y)
    for (int x = ix0; x <= ix1; ++x) {
      const Vec2 st = applyH(*Hinv, Vec2(x, y));
      if (!(st.x() >= 0 && st.x() < 1 && st.y() >= 0 && st.y() < 1)) continue;
      const int cx = std::min(cells - 1, static_cast<int>(st.x() * cells));
      const int cy = std::min(cells - 1, static_cast<int>(st.y() * cells));
      out.at<uint8_t>(y, x) = marker->at<uint8_t>(cy, cx);
    }
  return true;
}

std::optional<Quad> detectAruco(const cv::Mat& binary, const ArucoSpec& spec) {
  if (binary.empty() || binary.type() != CV_8UC1) return std::nullopt;
  const auto dict = dictionaryFor(spec);
  if (!dict) return std::nullopt;
  std::vector<std::vector<cv::Point2f>> corners, rejected;
  std::vector<int> ids;
#if STICKIES_NEW_ARUCO
  cv::aruco::DetectorParameters params;
  params.cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  const cv::aruco::ArucoDetector detector(*dict, params);
  detector.detectMarkers(binary, corners, ids, rejected);
#else
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  cv::aruco::detectMarkers(binary, cv::makePtr<cv::aruco::Dictionary>(*dict), corners, ids, params, rejected);
#endif
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] != spec.marker_id || corners[i].size() != 4) continue;
    Quad q;
    for (int k = 0; k < 4; ++k) q[k] = Vec2(corners[i][k].x, corners[i][k].y);
    return q;
  }
  return std::nullopt;
}

}  // namespace stickies

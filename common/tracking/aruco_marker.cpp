#include "tracking/aruco_marker.h"

#include <map>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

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

cv::Ptr<cv::aruco::Dictionary> dictionaryFor(const ArucoSpec& spec) {
  const auto it = dictionaries().find(spec.dictionary);
  if (it == dictionaries().end()) return nullptr;
  auto dict = cv::aruco::getPredefinedDictionary(it->second);
  if (spec.marker_id < 0 || spec.marker_id >= dict->bytesList.rows) return nullptr;
  return dict;
}

}  // namespace

bool isKnownArucoDictionary(const std::string& name) { return dictionaries().count(name) > 0; }

std::optional<cv::Mat> arucoMarkerImage(const ArucoSpec& spec, int side) {
  auto dict = dictionaryFor(spec);
  if (!dict || side < dict->markerSize + 2) return std::nullopt;
  cv::Mat img;
  cv::aruco::drawMarker(dict, spec.marker_id, side, img, 1);
  return img;
}

bool renderArucoInto(cv::Mat& out, const Quad& corners, const ArucoSpec& spec, bool inverted) {
  if (out.empty() || out.type() != CV_8UC1) return false;
  auto dict = dictionaryFor(spec);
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
  auto dict = dictionaryFor(spec);
  if (!dict) return std::nullopt;
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> corners, rejected;
  std::vector<int> ids;
  cv::aruco::detectMarkers(binary, dict, corners, ids, params, rejected);
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] != spec.marker_id || corners[i].size() != 4) continue;
    Quad q;
    for (int k = 0; k < 4; ++k) q[k] = Vec2(corners[i][k].x, corners[i][k].y);
    return q;
  }
  return std::nullopt;
}

}  // namespace stickies

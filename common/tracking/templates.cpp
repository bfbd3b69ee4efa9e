#include "tracking/templates.h"

#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "tracking/esm.h"

namespace stickies {

// Fills `tp` with every pixel of the n x n template `t` (CV_32FC1): centred
// coordinates, value and central-difference gradient w.r.t. (u, v).
void templatePointsFromImage(const cv::Mat& t, esm::TemplatePoints& tp) {
  const int n = t.rows;
  tp.reserve(n * n);
  tp.clear();
  const float scale = 0.5f * n;  // d/du = d/dx * dx/du, x = (u+1) n/2 - 0.5
  for (int y = 0; y < n; ++y) {
    const float* row = t.ptr<float>(y);
    const float* up = t.ptr<float>(std::max(y - 1, 0));
    const float* dn = t.ptr<float>(std::min(y + 1, n - 1));
    const float ys = (y == 0 || y == n - 1) ? 1.0f : 0.5f;
    for (int x = 0; x < n; ++x) {
      const int l = std::max(x - 1, 0), r = std::min(x + 1, n - 1);
      const float xs = (x == 0 || x == n - 1) ? 1.0f : 0.5f;
      const float u = 2.0f * (x + 0.5f) / n - 1.0f, v = 2.0f * (y + 0.5f) / n - 1.0f;
      tp.push(u, v, row[x], scale * xs * (row[r] - row[l]), scale * ys * (dn[x] - up[x]));
    }
  }
}


bool TrackingTemplates::valid() const {
  return !iplus.empty() && iplus.type() == CV_32FC1 && iplus.size() == iminus.size() && iplus.rows == iplus.cols &&
         iminus.type() == CV_32FC1 && std::isfinite(iplus_mean) && std::isfinite(iminus_mean) && iplus_mean > 0.0 &&
         checkQuad(surface_corners) == QuadStatus::kOk;
}

Mat3 templatePixelToCentred(int n) {
  Mat3 S;
  const double k = 2.0 / n;
  S << k, 0, 0.5 * k - 1.0, 0, k, 0.5 * k - 1.0, 0, 0, 1;
  return S;
}

std::optional<cv::Mat> sampleQuad(const cv::Mat& image, const Quad& corners, int n) {
  if (image.empty() || image.type() != CV_8UC1 || n < 4) return std::nullopt;
  if (checkQuad(corners) != QuadStatus::kOk) return std::nullopt;
  const auto P = esm::poseFromCorners(corners);
  if (!P) return std::nullopt;
  const Mat3 M = *P * templatePixelToCentred(n);  // template px -> camera px
  cv::Mat Mcv;
  cv::eigen2cv(M, Mcv);
  cv::Mat src32;
  image.convertTo(src32, CV_32F);
  cv::Mat out;
  cv::warpPerspective(src32, out, Mcv, cv::Size(n, n), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                      cv::BORDER_REPLICATE);
  return out;
}

std::optional<TrackingTemplates> makeTemplates(const cv::Mat& white, const cv::Mat& black, const Quad& corners,
                                               int n) {
  return makeTemplates(white, corners, black, corners, corners, n);
}

std::optional<TrackingTemplates> makeTemplates(const cv::Mat& white, const Quad& white_corners, const cv::Mat& black,
                                               const Quad& black_corners, const Quad& corners, int n) {
  auto ip = sampleQuad(white, white_corners, n);
  auto im = sampleQuad(black, black_corners, n);
  auto ipf = sampleQuad(white, white_corners, n * TrackingTemplates::kDivisorScale);
  auto imf = sampleQuad(black, black_corners, n * TrackingTemplates::kDivisorScale);
  if (!ip || !im || !ipf || !imf) return std::nullopt;
  TrackingTemplates t;
  t.iplus = *ip;
  t.iminus = *im;
  t.iplus_fine = *ipf;
  t.iminus_fine = *imf;
  t.iplus_mean = cv::mean(t.iplus)[0];
  t.iminus_mean = cv::mean(t.iminus)[0];
  t.surface_corners = corners;
  if (!t.valid()) return std::nullopt;
  return t;
}

}  // namespace stickies

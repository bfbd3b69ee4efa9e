#include "support/templates_msg.h"

#include <cmath>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "support/convert.h"

namespace stickies::support {

std::optional<TrackingTemplates> templatesFromMessage(const templates_t& m, std::string* why) {
  auto fail = [&](const char* w) -> std::optional<TrackingTemplates> {
    if (why) *why = w;
    return std::nullopt;
  };
  if (m.size < 8 || m.size > 1024 || m.n != static_cast<int32_t>(m.size) * m.size ||
      m.iplus.size() != static_cast<size_t>(m.n) || m.iminus.size() != static_cast<size_t>(m.n))
    return fail("template sizes do not match");
  TrackingTemplates t;
  t.iplus = cv::Mat(m.size, m.size, CV_32FC1);
  t.iminus = cv::Mat(m.size, m.size, CV_32FC1);
  std::memcpy(t.iplus.ptr<float>(), m.iplus.data(), sizeof(float) * static_cast<size_t>(m.n));
  std::memcpy(t.iminus.ptr<float>(), m.iminus.data(), sizeof(float) * static_cast<size_t>(m.n));
  t.iplus_mean = m.iplus_mean;
  t.iminus_mean = m.iminus_mean;
  t.surface_corners = toQuad(m.surface_corners);
  // Checked before the resize: cv::resize of NaN/Inf is defined but pointless.
  if (!std::isfinite(t.iplus_mean) || !std::isfinite(t.iminus_mean) || !cv::checkRange(t.iplus) ||
      !cv::checkRange(t.iminus) || !allFinite(t.surface_corners) || !t.valid())
    return fail("non-finite or invalid templates");
  const cv::Size fine(m.size * TrackingTemplates::kDivisorScale, m.size * TrackingTemplates::kDivisorScale);
  cv::resize(t.iplus, t.iplus_fine, fine, 0, 0, cv::INTER_LINEAR);
  cv::resize(t.iminus, t.iminus_fine, fine, 0, 0, cv::INTER_LINEAR);
  return t;
}

bool templatesToMessage(const TrackingTemplates& t, templates_t& m) {
  if (t.iplus.empty() || t.iplus.type() != CV_32FC1 || t.iplus.rows != t.iplus.cols || t.iplus.rows > 1024 ||
      t.iminus.type() != CV_32FC1 || t.iminus.size() != t.iplus.size())
    return false;
  const int n = t.iplus.rows;
  m.size = static_cast<int16_t>(n);
  m.n = n * n;
  m.iplus.resize(static_cast<size_t>(m.n));
  m.iminus.resize(static_cast<size_t>(m.n));
  // Row by row: the Mats may be views with a stride.
  for (int y = 0; y < n; ++y) {
    std::memcpy(m.iplus.data() + static_cast<size_t>(y) * n, t.iplus.ptr<float>(y), sizeof(float) * n);
    std::memcpy(m.iminus.data() + static_cast<size_t>(y) * n, t.iminus.ptr<float>(y), sizeof(float) * n);
  }
  m.iplus_mean = t.iplus_mean;
  m.iminus_mean = t.iminus_mean;
  fromQuad(t.surface_corners, m.surface_corners);
  return true;
}

}  // namespace stickies::support

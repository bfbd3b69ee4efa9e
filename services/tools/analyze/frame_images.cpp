#include "frame_images.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <spdlog/spdlog.h>

#include "browser_video.h"
#include "stickies/frame_t.hpp"
#include "util/stats.h"

namespace stickies::analyze {

cv::Mat inlineImage(const frame_t& f, std::string* why) {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return cv::Mat();
  };
  if (f.transport != frame_t::TRANSPORT_INLINE) return fail("not TRANSPORT_INLINE");
  if (f.width <= 0 || f.height <= 0) return fail("bad image size");
  if (f.roi_width <= 0 || f.roi_height <= 0 || f.roi_x < 0 || f.roi_y < 0 || f.roi_x + f.roi_width > f.width ||
      f.roi_y + f.roi_height > f.height)
    return fail("roi outside the image");
  const size_t px = static_cast<size_t>(f.roi_width) * static_cast<size_t>(f.roi_height);
  int type = 0;
  if (f.data.size() == px) {
    type = CV_8UC1;
  } else if (f.data.size() == 3 * px) {
    type = CV_8UC3;  // not in the contract (Mono8), accepted: a colour observer view
  } else {
    return fail("data_size is not roi_width * roi_height");
  }
  cv::Mat full(f.height, f.width, type, cv::Scalar::all(0));
  const cv::Mat roi(f.roi_height, f.roi_width, type, const_cast<uint8_t*>(f.data.data()));
  roi.copyTo(full(cv::Rect(f.roi_x, f.roi_y, f.roi_width, f.roi_height)));
  return full;
}

FrameImages::FrameImages(int max_video_frames, int snapshot_pool)
    : video_(static_cast<size_t>(std::max(1, max_video_frames))),
      observer_snap_(static_cast<size_t>(std::max(1, snapshot_pool))),
      camera_snap_(static_cast<size_t>(std::max(1, snapshot_pool))) {}

void FrameImages::addObserver(int64_t seq, int64_t sim_time_us, const cv::Mat& img) {
  ++observer_count_;
  ObserverFrame of;
  of.sim_time_us = sim_time_us;
  if (seq % video_.stride() == 0) {
    cv::imencode(".jpg", img, of.jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
    video_.add(seq, std::move(of));
  }
  if (seq % observer_snap_.stride() == 0) observer_snap_.add(seq, img.clone());
}

void FrameImages::addCamera(int64_t seq, const cv::Mat& img) {
  ++camera_count_;
  if (seq % camera_snap_.stride() == 0) camera_snap_.add(seq, img.clone());
}

namespace {

/// Up to n seqs spread over the pool (1/(n+1), 2/(n+1), ...), preferring
/// `prefer`.
std::vector<int64_t> pick(const std::vector<int64_t>& all, int n, const std::function<bool(int64_t)>& prefer) {
  std::vector<int64_t> pool;
  for (int64_t s : all)
    if (prefer(s)) pool.push_back(s);
  if (pool.empty()) pool = all;
  std::vector<int64_t> out;
  if (pool.empty() || n <= 0) return out;
  for (int i = 1; i <= n; ++i) {
    const size_t k = std::min(pool.size() - 1, pool.size() * static_cast<size_t>(i) / static_cast<size_t>(n + 1));
    if (std::find(out.begin(), out.end(), pool[k]) == out.end()) out.push_back(pool[k]);
  }
  return out;
}

cv::Mat toBgr(const cv::Mat& m) {
  cv::Mat c;
  if (m.channels() == 1)
    cv::cvtColor(m, c, cv::COLOR_GRAY2BGR);
  else
    c = m.clone();
  return c;
}

void drawQuad(cv::Mat& img, const double q[4][2], double scale, const cv::Scalar& colour, int thickness) {
  constexpr int kShift = 4;  // sub-pixel drawing
  std::vector<cv::Point> pts;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(q[i][0]) || !std::isfinite(q[i][1])) return;
    // pixel (i, j) has its centre at (i, j): map the centre of a scaled pixel
    const double x = (q[i][0] + 0.5) * scale - 0.5, y = (q[i][1] + 0.5) * scale - 0.5;
    if (std::abs(x) > 1e5 || std::abs(y) > 1e5) return;
    pts.emplace_back(static_cast<int>(std::lround(x * (1 << kShift))), static_cast<int>(std::lround(y * (1 << kShift))));
  }
  cv::polylines(img, pts, true, colour, thickness, cv::LINE_AA, kShift);
  cv::circle(img, pts[0], 3 << kShift, colour, thickness, cv::LINE_AA, kShift);  // TL
}

}  // namespace

std::vector<std::string> FrameImages::write(const std::filesystem::path& dir, int snapshots,
                                            const std::function<bool(int64_t)>& prefer,
                                            const std::function<Quads(int64_t)>& quads) const {
  std::vector<std::string> written;
  // Observer video.
  if (!video_.items().empty()) {
    std::vector<double> dts;
    int64_t prev = -1;
    for (const auto& [seq, of] : video_.items()) {
      if (prev >= 0 && of.sim_time_us > prev) dts.push_back(static_cast<double>(of.sim_time_us - prev));
      prev = of.sim_time_us;
    }
    double fps = 30;
    if (!dts.empty()) fps = std::clamp(1e6 / stats::median(std::move(dts)), 1.0, 120.0);
    cv::Mat first = cv::imdecode(video_.items().begin()->second.jpeg, cv::IMREAD_COLOR);
    if (!first.empty()) {
      cv::VideoWriter vw;
      const std::string name = openBrowserVideo(vw, dir, "observer", fps, first.size());
      if (vw.isOpened()) {
        for (const auto& [seq, of] : video_.items()) {
          cv::Mat m = cv::imdecode(of.jpeg, cv::IMREAD_COLOR);
          if (m.empty()) continue;
          if (m.size() != first.size()) cv::resize(m, m, first.size());
          vw.write(m);
        }
        vw.release();
        written.push_back(name);
        spdlog::info("{}: {} frames at {:.1f} fps", name, video_.items().size(), fps);
      } else {
        spdlog::warn("cannot open a video writer (avc1, mp4v or MJPG) in {}", dir.string());
      }
    }
  }
  // Observer snapshots.
  {
    std::vector<int64_t> seqs;
    for (const auto& kv : observer_snap_.items()) seqs.push_back(kv.first);
    for (int64_t s : pick(seqs, snapshots, prefer)) {
      const std::string name = "observer_" + std::to_string(s) + ".png";
      if (cv::imwrite((dir / name).string(), observer_snap_.items().at(s))) written.push_back(name);
    }
  }
  // Camera snapshots with quads: tracked surface green, tracked fiducial
  // red, true surface thin white over blue.
  {
    std::vector<int64_t> seqs;
    for (const auto& kv : camera_snap_.items()) seqs.push_back(kv.first);
    for (int64_t s : pick(seqs, snapshots, prefer)) {
      const cv::Mat& src = camera_snap_.items().at(s);
      const double scale = src.cols < 800 ? 2.0 : 1.0;
      cv::Mat big;
      cv::resize(src, big, cv::Size(), scale, scale, cv::INTER_NEAREST);
      cv::Mat img = toBgr(big);
      const Quads q = quads(s);
      // truth: a blue halo under the tracked quads, a thin white line over them
      if (q.truth) drawQuad(img, q.truth_px, scale, cv::Scalar(255, 80, 0), 4);
      if (q.surface) drawQuad(img, q.surface_px, scale, cv::Scalar(0, 220, 0), 2);
      if (q.fiducial) drawQuad(img, q.fiducial_px, scale, cv::Scalar(0, 0, 255), 2);
      if (q.truth) drawQuad(img, q.truth_px, scale, cv::Scalar(255, 255, 255), 1);
      cv::putText(img, "seq " + std::to_string(s) + "  green: tracked surface  red: tracked fiducial  white/blue: true surface",
                  cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
      cv::putText(img, "seq " + std::to_string(s) + "  green: tracked surface  red: tracked fiducial  white/blue: true surface",
                  cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
      const std::string name = "camera_" + std::to_string(s) + ".png";
      if (cv::imwrite((dir / name).string(), img)) written.push_back(name);
    }
  }
  return written;
}

}  // namespace stickies::analyze

#include "synthetic.h"

#include <opencv2/imgproc.hpp>

#include "tracking/aruco_marker.h"

namespace stickies::testing {

cv::Mat proceduralTexture(int size, uint64_t seed, float lo, float hi) {
  cv::RNG rng(seed);
  cv::Mat acc = cv::Mat::zeros(size, size, CV_32FC1);
  double weight = 1.0;
  for (double sigma : {24.0, 10.0, 4.0, 1.5}) {
    cv::Mat n(size, size, CV_32FC1);
    rng.fill(n, cv::RNG::NORMAL, 0.0, 1.0);
    cv::GaussianBlur(n, n, cv::Size(0, 0), sigma);
    cv::normalize(n, n, -1.0, 1.0, cv::NORM_MINMAX);
    acc += weight * n;
    weight *= 0.7;
  }
  cv::normalize(acc, acc, lo, hi, cv::NORM_MINMAX);
  return acc;
}

Quad randomSurfaceQuad(cv::RNG& rng, double cx, double cy, double side, double jitter) {
  const double h = side / 2;
  Quad q = {Vec2(cx - h, cy - h), Vec2(cx + h, cy - h), Vec2(cx + h, cy + h), Vec2(cx - h, cy + h)};
  const double a = rng.uniform(-0.3, 0.3);
  for (Vec2& p : q) {
    const Vec2 d = p - Vec2(cx, cy);
    p = Vec2(cx + std::cos(a) * d.x() - std::sin(a) * d.y(), cy + std::sin(a) * d.x() + std::cos(a) * d.y());
    p += Vec2(rng.uniform(-jitter, jitter), rng.uniform(-jitter, jitter));
  }
  return q;
}

Quad rotatedSquare(double cx, double cy, double side, double angle_deg) {
  const double a = angle_deg * M_PI / 180.0, h = side / 2;
  const double c = std::cos(a), s = std::sin(a);
  Quad q;
  const double xy[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (int i = 0; i < 4; ++i) q[i] = Vec2(cx + c * xy[i][0] - s * xy[i][1], cy + s * xy[i][0] + c * xy[i][1]);
  return q;
}

Quad perturb(const Quad& q, double sigma, cv::RNG& rng) {
  Quad out = q;
  for (Vec2& p : out) p += Vec2(rng.gaussian(sigma), rng.gaussian(sigma));
  return out;
}

cv::Mat renderScene(const cv::Mat& texture, const SceneSpec& s) {
  const double n = texture.rows;
  const Quad tex_quad = rectQuad(n / 4, n / 4, n / 2, n / 2);
  const auto cam_to_tex = homographyFrom4(s.surface, tex_quad);
  const auto cam_to_fid = homographyFrom4(s.fiducial, unitSquare());
  CV_Assert(cam_to_tex && cam_to_fid);
  cv::Mat marker;
  if (s.aruco) {
    marker = cv::Mat::zeros(s.image, CV_8UC1);
    renderArucoInto(marker, s.fiducial, ArucoSpec{}, s.aruco_inverted);
  }
  cv::Mat img(s.image, CV_32FC1);
  for (int y = 0; y < s.image.height; ++y)
    for (int x = 0; x < s.image.width; ++x) {
      const Vec2 t = applyH(*cam_to_tex, Vec2(x, y));
      float refl = 0.05f;  // background beyond the sheet
      if (t.x() >= 0 && t.y() >= 0 && t.x() < n - 1 && t.y() < n - 1) {
        const int ix = static_cast<int>(t.x()), iy = static_cast<int>(t.y());
        const float ax = static_cast<float>(t.x() - ix), ay = static_cast<float>(t.y() - iy);
        refl = (1 - ax) * (1 - ay) * texture.at<float>(iy, ix) + ax * (1 - ay) * texture.at<float>(iy, ix + 1) +
               (1 - ax) * ay * texture.at<float>(iy + 1, ix) + ax * ay * texture.at<float>(iy + 1, ix + 1);
      }
      double lit = 0.0;
      if (s.aruco) {
        lit = marker.at<uint8_t>(y, x) > 127 ? 1.0 : 0.0;
      } else if (s.light == Light::kAllOn) {
        lit = 1.0;
      } else if (s.light == Light::kFiducial) {
        const Vec2 f = applyH(*cam_to_fid, Vec2(x, y));
        lit = s.layout.lit(f.x(), f.y(), s.polarity) ? 1.0 : 0.0;
      }
      img.at<float>(y, x) = static_cast<float>(refl * (s.ambient + s.projector * lit));
    }
  if (s.blur_sigma > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), s.blur_sigma);
  if (s.noise_sigma > 0) {
    cv::RNG rng(s.noise_seed);
    cv::Mat noise(s.image, CV_32FC1);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, s.noise_sigma);
    img += noise;
  }
  cv::Mat out;
  img.convertTo(out, CV_8UC1);  // rounds and saturates
  return out;
}

}  // namespace stickies::testing

namespace stickies::testing {

TrackingCase makeCase(uint64_t seed, const CaseOptions& opt) {
  cv::RNG rng(seed * 7919 + 17);
  TrackingCase c;
  c.texture = proceduralTexture(256, seed);
  c.surface_truth = randomSurfaceQuad(rng, 320 + rng.uniform(-60., 60.), 240 + rng.uniform(-40., 40.), opt.side, 8.0);
  c.fiducial_truth = perturb(c.surface_truth, opt.sigma_f, rng);
  c.polarity = (seed % 2) ? Polarity::kNotF : Polarity::kF;
  SceneSpec s;
  s.surface = c.surface_truth;
  s.fiducial = c.fiducial_truth;
  s.ambient = opt.ambient;
  s.projector = opt.projector;
  s.noise_sigma = opt.noise_sigma;
  s.polarity = c.polarity;
  s.noise_seed = seed * 3 + 1;
  s.light = Light::kAllOn;
  c.white = renderScene(c.texture, s);
  s.noise_seed = seed * 3 + 2;
  s.light = Light::kOff;
  c.black = renderScene(c.texture, s);
  s.noise_seed = seed * 3 + 3;
  s.light = Light::kFiducial;
  c.lit = renderScene(c.texture, s);
  return c;
}

}  // namespace stickies::testing

#pragma once
// Seeded synthetic captures for the unit tests: a procedural texture on a
// plane seen by a camera, lit by ambient light and, optionally, by the
// fiducial. Ground truth is exact. (The full virtual rig is common/rig; the
// tests of the tracking core only need this much and stay independent of it.)
#include <cstdint>

#include <opencv2/core.hpp>

#include "geometry/homography.h"
#include "tracking/fiducial_pattern.h"

namespace stickies::testing {

/// Smooth multi-scale random reflectance in [lo, hi], CV_32FC1, size x size.
cv::Mat proceduralTexture(int size, uint64_t seed, float lo = 0.15f, float hi = 1.0f);

/// A plausible surface quad near the image centre with perspective:
/// side ~`side` px, corners jittered by `jitter` px.
Quad randomSurfaceQuad(cv::RNG& rng, double cx, double cy, double side, double jitter);

/// A square of `side` px centred at (cx, cy), turned by `angle_deg` (TL TR BR BL before the turn).
Quad rotatedSquare(double cx, double cy, double side, double angle_deg);

/// Quad + N(0, sigma^2) on every coordinate.
Quad perturb(const Quad& q, double sigma, cv::RNG& rng);

enum class Light { kOff, kAllOn, kFiducial };

struct SceneSpec {
  cv::Size image{640, 480};
  Quad surface{};        ///< where the texture's central square lands (camera px)
  Quad fiducial{};       ///< where the fiducial corners land (camera px)
  Polarity polarity = Polarity::kF;
  Light light = Light::kAllOn;
  double ambient = 60.0;    ///< 8-bit value of white paper, unlit
  double projector = 90.0;  ///< added by a lit projector pixel on white paper
  double blur_sigma = 0.6;  ///< optics, camera px
  double noise_sigma = 1.0; ///< read noise, 8-bit
  uint64_t noise_seed = 1;
  FiducialLayout layout;
  bool aruco = false, aruco_inverted = false;  ///< light = marker over the surface quad instead
};

/// Renders the camera image (CV_8UC1). The texture's central half
/// [size/4, 3 size/4]^2 maps to `surface`.
cv::Mat renderScene(const cv::Mat& texture, const SceneSpec& spec);

}  // namespace stickies::testing

namespace stickies::testing {

/// One seeded tracking case: texture, ground-truth quads, and the captures
/// the evaluation protocol uses (all-on, all-off, fiducial).
struct TrackingCase {
  cv::Mat texture;
  Quad surface_truth{}, fiducial_truth{};
  cv::Mat white, black, lit;  ///< all-on, all-off, fiducial (of `polarity`)
  Polarity polarity = Polarity::kF;
};

struct CaseOptions {
  double sigma_f = 2.0;      ///< fiducial corner displacement from the surface, px
  double ambient = 60.0;
  double projector = 90.0;
  double noise_sigma = 1.0;
  double side = 130.0;       ///< surface quad side, px
};

TrackingCase makeCase(uint64_t seed, const CaseOptions& opt = {});

}  // namespace stickies::testing

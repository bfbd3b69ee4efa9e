#pragma once
// Projector images for the rig: what the DMD shows during the one binary
// frame the camera exposes. All are CV_8UC1 of the projector's size,
// 0..255 = fraction of the exposure a mirror is on. Each helper overwrites
// the whole image (never allocates when `out` already has that size and type).
#include <optional>

#include <opencv2/core.hpp>

#include "geometry/homography.h"
#include "geometry/quad.h"
#include "tracking/aruco_marker.h"
#include "tracking/fiducial_pattern.h"

namespace stickies::rig {

enum class PatternKind : uint8_t { kF, kNotF, kWhite, kBlack, kAruco, kArucoInv, kContent };
const char* toString(PatternKind k);

/// Uniform images (all on / all off).
void makeWhite(cv::Mat& out, cv::Size projector_size);
void makeBlack(cv::Mat& out, cv::Size projector_size);

/// F or ~F with its fiducial corners at `corners_px` (projector pixels, TL,
/// TR, BR, BL), black elsewhere (FiducialLayout::renderInto).
void makeFiducial(cv::Mat& out, cv::Size projector_size, const Quad& corners_px, Polarity polarity,
                  const FiducialLayout& layout = {});

/// The ArUco marker (or its inverse) over `corners_px`, black elsewhere.
/// False for an unknown dictionary / id (the image is then all black).
bool makeAruco(cv::Mat& out, cv::Size projector_size, const Quad& corners_px, const ArucoSpec& spec, bool inverted);

/// A content frame: any CV_8UC1 image warped by `content_to_projector`
/// (content px -> projector px), bilinear, black outside.
void makeContent(cv::Mat& out, cv::Size projector_size, const cv::Mat& content8u, const Mat3& content_to_projector);

/// The content homography that puts the whole content image onto
/// `corners_px`: its outer corners (-0.5,-0.5), (w-0.5,-0.5), (w-0.5,h-0.5),
/// (-0.5,h-0.5) (pixel-centre convention) to TL, TR, BR, BL.
std::optional<Mat3> contentHomography(cv::Size content_size, const Quad& corners_px);

}  // namespace stickies::rig

#pragma once
// The content the projector maps onto the surface (the "sticky"): an image
// file, or a generated test card when none is given. CV_8UC1.
#include <string>

#include <opencv2/core.hpp>

#include "geometry/homography.h"
#include "geometry/quad.h"

namespace stickies::rig {

/// A test card: border, grid, circles and a label, so that a misplacement
/// or a distortion is easy to see in the observer view.
cv::Mat makeTestCard(cv::Size size);

/// Loads `path` as greyscale (throws std::runtime_error naming the file when
/// unreadable, corrupt or larger than OpenCV's 2^30 pixels); an empty path
/// gives makeTestCard(size).
cv::Mat loadContent(const std::string& path, cv::Size size);

/// True when `path` has the DICOM signature ("DICM" at byte 128). OpenCV
/// hands such a file to libgdcm, whose reader aborts the process on an
/// assertion when the file is malformed; no content or texture is DICOM, so
/// loadContent and loadReflectance refuse these files before imread.
bool isDicomFile(const std::string& path);

/// The time-averaged projector image a person sees in tracking mode: content
/// in the `content_share` of the binary frames that are not fiducials,
/// F and ~F averaging to half intensity over the fiducial quad in the rest.
/// `content_h`: content unit square -> projector px. No allocation when `out`
/// and `scratch` already have the projector's size.
/// `fiducial_visible` false (init / blank): only the content share is drawn.
/// `content_visible` false (a TRACK with its content hidden): the content
/// slots stay dark, only the fiducial is drawn.
/// The content is warped only inside the box its bilinear footprint can
/// reach, the fiducial drawn only inside its own box (the whole image when
/// the content's homography has a pole over it): about a tenth of the work
/// for a sheet of the default size. Pixels may differ from
/// composeObserverPatternReference by one level where OpenCV's 1/32 px
/// fixed-point position rounds the other way (the box's origin changes the
/// last bits of the double sums); none differs by more
/// (tests/common/rig/test_observer_pattern.cpp).
void composeObserverPattern(const cv::Mat& content8u, const Mat3& content_h, const Quad& fiducial, bool fiducial_visible,
                            double content_share, cv::Size projector_size, cv::Mat& scratch, cv::Mat& out,
                            bool content_visible = true);

/// The same over the whole projector image (one warpPerspective of every
/// pixel, a fresh full-size mask): the previous implementation, kept as the
/// reference composeObserverPattern is tested and benchmarked against.
void composeObserverPatternReference(const cv::Mat& content8u, const Mat3& content_h, const Quad& fiducial,
                                     bool fiducial_visible, double content_share, cv::Size projector_size,
                                     cv::Mat& scratch, cv::Mat& out, bool content_visible = true);

/// The box of `size` that a warp of a `src_size` image by `src_to_dst`
/// (bilinear, constant border) can write non-zero: the image of the source
/// rectangle grown by one pixel, plus `margin_px`, clipped to `size`. The
/// whole of `size` when any corner maps to or behind the pole (denominators
/// not all of one sign, or not finite); empty when nothing of it is inside.
cv::Rect warpFootprint(cv::Size src_size, const Mat3& src_to_dst, cv::Size size, int margin_px = 2);

}  // namespace stickies::rig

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
void composeObserverPattern(const cv::Mat& content8u, const Mat3& content_h, const Quad& fiducial, bool fiducial_visible,
                            double content_share, cv::Size projector_size, cv::Mat& scratch, cv::Mat& out,
                            bool content_visible = true);

}  // namespace stickies::rig

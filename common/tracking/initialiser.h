#pragma once
// Initialisation from the four init captures (paper sec. 4.1).
//
// The projector shows WHITE, BLACK, ARUCO and ARUCO_INV (the marker drawn in
// the user's rectangle) in place of four fiducial frames. Per pixel, the
// threshold is (WHITE + BLACK)/2; a pixel is marker-white when ARUCO is above
// it and ARUCO_INV below, marker-black for the reverse, and background
// otherwise (not lit by the marker, or too little contrast). The detected
// marker corners become the surface corners; I+ and I- are sampled from WHITE
// and BLACK over them; H_pc (camera -> projector on the surface plane) comes
// from the marker corners and the rectangle. While the sheet moves, the
// marker corners (ARUCO, t2) and WHITE / BLACK (t0, t1) see different sheet
// points: the motion is measured (tracking/init_motion.h) and the templates
// sampled where the marker's sheet points were; an unmeasurable or unsteady
// motion fails the attempt (kMoving) rather than give biased templates.
//
// A failed attempt is a result, not an exception: the caller retries with
// the next four init frames.
#include <string_view>

#include <opencv2/core.hpp>

#include "geometry/homography.h"
#include "tracking/aruco_marker.h"
#include "tracking/init_motion.h"
#include "tracking/templates.h"

namespace stickies {

struct InitFrames {
  cv::Mat white, black, aruco, aruco_inv;  ///< CV_8UC1, same size
};

struct InitConfig {
  ArucoSpec marker;
  int template_size = 112;
  double min_contrast = 8.0;  ///< 8-bit; WHITE - BLACK below this is background
  /// Re-fit the marker's four outer edges on the grey difference images
  /// (ARUCO_INV - ARUCO against WHITE - BLACK, a blurred-step model per edge)
  /// and intersect them; off = ArUco's own corners (on the binarised image).
  bool refine_edges = true;
  InitMotionConfig motion;
};

enum class InitFailure : uint8_t { kNone, kBadInput, kLowContrast, kNoMarker, kBadQuad, kMoving };
std::string_view toString(InitFailure f);

struct InitResult {
  InitFailure failure = InitFailure::kBadInput;
  TrackingTemplates templates;
  Quad surface_corners{};          ///< camera px
  Quad aruco_corners{};            ///< the detector's corners, before the edge refinement
  bool edges_refined = false;      ///< surface_corners come from the edge fit
  InitMotion motion;               ///< the sheet's motion across the captures (kMoving: why it failed)
  Mat3 H_pc = Mat3::Identity();    ///< camera px -> projector px
  cv::Mat binary;                  ///< the binarised marker image (for pictures)
  bool ok() const { return failure == InitFailure::kNone; }
};

InitResult initialise(const InitFrames& frames, const Quad& projector_rect, const InitConfig& cfg);

}  // namespace stickies

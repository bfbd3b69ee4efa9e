#pragma once
// The textured plane: a sheet of paper with a printed texture, its physical
// size, and the plane-induced homographies that map camera pixels to texture
// and projector pixels for one pose.
//
// Plane frame: origin at the centre of the sheet, x along the texture's
// columns (right), y along its rows (down), z = x cross y (into the sheet,
// i.e. away from a viewer who sees the texture upright), mm. A point of the
// sheet is (a, b, 0). The sheet spans [-W/2, W/2] x [-H/2, H/2] with W the
// configured width and H = W * rows / cols.
//
// Texel convention: like pixels, texel (i, j) of level 0 has its centre at
// (i, j); the sheet spans [-0.5, cols-0.5] x [-0.5, rows-0.5] texels.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/quad.h"
#include "rig/camera_model.h"
#include "rig/pose.h"

namespace stickies::rig {

/// How image values map to reflectance.
enum class TextureEncoding {
  kSrgb,    ///< values are sRGB-encoded: decoded to linear, then luminance
  kLinear,  ///< values are already linear reflectance
};

/// Reads any image OpenCV can read (8/16-bit or float; grey, grey+alpha, BGR,
/// BGRA; alpha is ignored) and returns reflectance in [0, 1], CV_32FC1:
/// values scaled to [0, 1], sRGB-decoded when asked, then the Rec. 709
/// luminance Y = 0.2126 R + 0.7152 G + 0.0722 B of the linear channels.
/// Throws std::runtime_error naming the file when it cannot be read.
cv::Mat loadReflectance(const std::string& path, TextureEncoding encoding = TextureEncoding::kSrgb);

/// Axis-aligned rectangle on the sheet, plane coordinates (origin at the
/// centre), mm.
struct RectMm {
  double x_mm = -60.0, y_mm = -60.0;  ///< top-left corner
  double width_mm = 120.0, height_mm = 120.0;
};

/// One level of the texture pyramid, with a replicated border so that the
/// renderer's bilinear lookup needs no bounds checks inside the sheet.
struct TextureLevel {
  static constexpr int kPad = 2;  ///< texels of border on every side
  cv::Mat padded;                 ///< CV_32FC1, (cols_l + 2 kPad) x (rows_l + 2 kPad)
  /// The same texels as 16-bit bilinear quads, CV_16UC4: element (i, j) holds
  /// round(65535 rho) of texels (i, j), (i+1, j), (i, j+1), (i+1, j+1), so the
  /// renderer fetches a pixel's four texels with one 64-bit load (gathers
  /// cost per element). 16 bits keep the quantisation (a 0.0023 DN step at
  /// the lit operating point) far below the sensor noise.
  cv::Mat quads;
  double scale = 1.0;  ///< u_l = scale * u_0 (scale = 2^-l; cv::pyrDown keeps centres aligned)
};

class TexturedPlane {
 public:
  static constexpr int kMaxTexels = 1 << 24;  ///< padded level-0 texels
  /// `reflectance`: CV_32FC1 in [0, 1]. `width_mm` > 0; the content rectangle
  /// must be non-empty and lie on the sheet. Throws std::invalid_argument.
  /// A texture of more than kMaxTexels texels (with the border) is first halved (cv::pyrDown)
  /// until it fits: the renderer indexes texels with exact float arithmetic
  /// (< 2^24), and such a texture is far finer than the camera anyway.
  TexturedPlane(const cv::Mat& reflectance, double width_mm, const RectMm& content = {});

  double widthMm() const { return width_mm_; }
  double heightMm() const { return height_mm_; }
  double texelMm() const { return texel_mm_; }  ///< level-0 texel size
  cv::Size textureSize() const { return levels_.front().padded.size() - cv::Size(2 * TextureLevel::kPad, 2 * TextureLevel::kPad); }
  const RectMm& content() const { return content_; }

  /// Content-rectangle corners on the sheet (plane mm), in the stickies corner
  /// order TL, TR, BR, BL: the points that become the surface corners.
  Quad contentCornersMm() const;
  /// Level-0 texel coordinates from plane mm (homogeneous, last row 0 0 1).
  Mat3 texelFromPlaneMm() const;
  /// Plane point (mm) to world, for a pose of the sheet.
  static Vec3 toWorld(const RigidTransform& plane_to_world, const Vec2& plane_mm) {
    return plane_to_world.apply(Vec3(plane_mm.x(), plane_mm.y(), 0.0));
  }

  /// Gaussian pyramid (cv::pyrDown) built once at construction; the renderer
  /// picks the level whose texels are about one camera pixel, so a texture
  /// much finer than the camera does not alias.
  int levels() const { return static_cast<int>(levels_.size()); }
  const TextureLevel& level(int l) const { return levels_[static_cast<size_t>(l)]; }
  /// Bilinear reflectance at level-0 texel coordinates (clamped to the sheet).
  /// For tests and tools, not the render loop.
  float reflectanceAt(const Vec2& texel) const;

 private:
  double width_mm_, height_mm_, texel_mm_;
  RectMm content_;
  std::vector<TextureLevel> levels_;
};

/// Homography from plane mm (a, b, 1) to a device's pixels, for a pose of
/// the sheet. Not normalised: the third component of H (a, b, 1) is the depth
/// of the point in the device frame (mm), so its sign says in front / behind.
Mat3 planeToImage(const RigidTransform& plane_to_world, const PinholeModel& device);

/// What the renderer needs for one pose: two homographies from camera pixels.
/// Both are scaled by positive factors only, so for a camera pixel x with
/// h = H (x, y, 1): h.z > 0 for cam_to_texel  <=>  the sheet's plane is in
/// front of the camera at x; and, when it is, cam_to_projector's h.z > 0
/// <=>  that point is in front of the projector.
struct PlaneHomographies {
  Mat3 cam_to_texel = Mat3::Identity();      ///< camera px -> level-0 texel
  Mat3 cam_to_projector = Mat3::Identity();  ///< camera px -> projector px
  Mat3 projector_to_cam = Mat3::Identity();  ///< projector px -> camera px (for truth)
  /// False when the camera centre lies (nearly) in the sheet's plane: the
  /// plane is seen edge-on and covers no pixel.
  bool plane_visible = false;
  /// True when the projector and the camera are on the same side of the
  /// sheet, i.e. the projector lights the face the camera sees.
  bool projector_lights_visible_face = false;
};

PlaneHomographies planeHomographies(const TexturedPlane& plane, const RigidTransform& plane_to_world,
                                    const PinholeModel& camera, const PinholeModel& projector);

}  // namespace stickies::rig

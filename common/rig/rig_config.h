#pragma once
// The rig's configuration: every parameter of camera_model, plane,
// trajectory and renderer from one YAML section (configs/rig.yaml, section
// "rig"), each with a default, every bad value a ConfigError naming the file
// and the key. Unknown keys inside the sub-sections this file owns (camera,
// projector, plane, render, motions) are errors too: a typo must not silently
// fall back to a default. Other keys of the rig section are left to the
// service that owns them.
//
// Relative paths (texture, CSV) are resolved against the directory of the
// config file when it came from a file, else against the working directory.
#include <string>

#include "rig/camera_model.h"
#include "rig/plane.h"
#include "rig/renderer.h"
#include "rig/scene.h"
#include "rig/trajectory.h"
#include "util/config.h"

namespace stickies::rig {

inline constexpr const char* kDefaultTexture = "/usr/share/doc/opencv-doc/examples/data/graf1.png";

struct RigConfig {
  PinholeModel camera = defaultCamera();  ///< rest pose
  PinholeModel projector = defaultProjector();
  Trajectory camera_motion;

  std::string texture_path = kDefaultTexture;
  TextureEncoding texture_encoding = TextureEncoding::kSrgb;
  /// Reflectance of the darkest ink relative to white paper: the texture is
  /// a print (black toner on copier paper reflects ~4%, optical density ~1.4).
  /// 0 = the image's own black.
  double black_level = 0.04;
  double plane_width_mm = 200.0;
  RectMm content;  ///< default: 120 mm square at the centre
  RigidTransform plane_rest_to_world{Mat3::Identity(), Vec3(0.0, 0.0, 600.0)};
  Trajectory plane_motion;

  RenderSettings render;

  /// "file: key" of the keys buildScene() may still reject (texture, content).
  std::string texture_where = "<defaults>: plane.texture";
  std::string content_where = "<defaults>: plane.content_rect_mm";
};

/// Parses the rig section; missing keys (or a missing sub-section) take the
/// defaults above. Loads CSV trajectories now, so a bad CSV fails here.
RigConfig parseRigConfig(const Config& rig_section);

/// Parses one motion section ({type: circular, frequency_hz: 4, ...}).
Trajectory parseTrajectory(const Config& motion_section);

/// Loads the texture and builds the scene; ConfigError naming the texture
/// key when the image cannot be read, or the content key when the content
/// rectangle does not fit on the sheet.
Scene buildScene(const RigConfig& config);

}  // namespace stickies::rig

#include "rig/rig_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "util/config.h"

namespace stickies::rig {
namespace {

using stickies::formatNumber;

[[noreturn]] void fail(const Config& c, const std::string& key, const std::string& what) {
  throw ConfigError(c.where(key) + ": " + what);
}


double positive(const Config& c, const std::string& key, double fallback) {
  const double v = c.get<double>(key, fallback);
  if (!(v > 0.0)) fail(c, key, "must be > 0, got " + formatNumber(v));
  return v;
}

double nonNegative(const Config& c, const std::string& key, double fallback) {
  const double v = c.get<double>(key, fallback);
  if (!(v >= 0.0)) fail(c, key, "must be >= 0, got " + formatNumber(v));
  return v;
}

int imageSide(const Config& c, const std::string& key, int fallback) {
  const int v = c.get<int>(key, fallback);
  if (v < 1 || v > 16384) fail(c, key, "must be in [1, 16384] px, got " + std::to_string(v));
  return v;
}

Vec3 vec3(const Config& c, const std::string& key, const Vec3& fallback) {
  if (!c.has(key)) return fallback;
  const auto v = c.get<std::vector<double>>(key);
  if (v.size() != 3) fail(c, key, "expected a list of 3 numbers, got " + std::to_string(v.size()));
  return Vec3(v[0], v[1], v[2]);
}

// Relative to the folder of the file that wrote `key` (a later --config layer, or the first file).
std::string resolvePath(const Config& c, const std::string& key, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.is_absolute()) return path;
  std::error_code ec;
  const fs::path file(c.fileOf(key));
  if (fs::is_regular_file(file, ec)) return (file.parent_path() / p).string();
  return path;
}

// Intrinsics: either a lens (focal_mm + pixel_um) or focal lengths in px.
Intrinsics parseIntrinsics(const Config& c, const Intrinsics& def, double def_focal_mm, double def_pixel_um) {
  Intrinsics k;
  k.width_px = imageSide(c, "width_px", def.width_px);
  k.height_px = imageSide(c, "height_px", def.height_px);
  const bool lens = c.has("focal_mm") || c.has("pixel_um");
  if (c.has("fx_px")) {
    if (lens) fail(c, "fx_px", "give either focal_mm/pixel_um or fx_px, not both");
    k.fx_px = positive(c, "fx_px", def.fx_px);
  } else if (lens || def_focal_mm > 0.0) {
    // A device without a default lens (the projector) needs both lens keys.
    const double f = def_focal_mm > 0.0 ? positive(c, "focal_mm", def_focal_mm) : positive(c, "focal_mm", c.get<double>("focal_mm"));
    const double p = def_pixel_um > 0.0 ? positive(c, "pixel_um", def_pixel_um) : positive(c, "pixel_um", c.get<double>("pixel_um"));
    k.fx_px = f / (p * 1e-3);
  } else {
    k.fx_px = def.fx_px;
  }
  k.fy_px = positive(c, "fy_px", k.fx_px);
  k.cx_px = c.get<double>("cx_px", 0.5 * (k.width_px - 1));
  k.cy_px = c.get<double>("cy_px", 0.5 * (k.height_px - 1));
  return k;
}

// Extrinsics: position plus either a look-at point (+ roll) or a rotation.
RigidTransform parseDeviceToWorld(const Config& c, const Vec3& def_position, const Vec3* def_look_at) {
  const Vec3 centre = vec3(c, "position_mm", def_position);
  if (c.has("rotation_deg") && c.has("look_at_mm")) fail(c, "rotation_deg", "give either look_at_mm or rotation_deg, not both");
  if (c.has("rotation_deg") || (!c.has("look_at_mm") && !def_look_at)) {
    if (c.has("roll_deg")) fail(c, "roll_deg", "only used with look_at_mm");
    const Vec3 rpy = vec3(c, "rotation_deg", Vec3::Zero());
    return RigidTransform{rotationFromRpyDeg(rpy[0], rpy[1], rpy[2]), centre};
  }
  const Vec3 target = vec3(c, "look_at_mm", def_look_at ? *def_look_at : Vec3::Zero());
  try {
    return RigidTransform{lookAtRotation(centre, target, c.get<double>("roll_deg", 0.0)), centre};
  } catch (const std::invalid_argument& e) {
    fail(c, "look_at_mm", e.what());
  }
}

PinholeModel parseDevice(const Config& c, const PinholeModel& def, double def_focal_mm, double def_pixel_um,
                         const Vec3* def_look_at, bool allow_motion) {
  std::set<std::string> keys = {"width_px", "height_px", "focal_mm", "pixel_um", "fx_px",    "fy_px",
                                "cx_px",    "cy_px",     "position_mm", "look_at_mm", "roll_deg", "rotation_deg"};
  if (allow_motion) keys.insert("motion");
  c.rejectUnknown({keys.begin(), keys.end()});
  const Intrinsics k = parseIntrinsics(c, def.intrinsics(), def_focal_mm, def_pixel_um);
  const RigidTransform d2w = parseDeviceToWorld(c, def.centreWorld(), def_look_at);
  return PinholeModel(k, d2w.inverse());
}

}  // namespace

Trajectory parseTrajectory(const Config& c) {
  const std::string type = c.get<std::string>("type", "static");
  if (type == "static") {
    c.rejectUnknown({"type"});
    return Trajectory::still();
  }
  if (type == "circular") {
    c.rejectUnknown({"type", "frequency_hz", "radius_mm"});
    return Trajectory::circular(nonNegative(c, "frequency_hz", 4.0), nonNegative(c, "radius_mm", 20.0));
  }
  if (type == "shake") {
    c.rejectUnknown({"type", "frequency_hz", "amplitude_mm"});
    return Trajectory::shake(nonNegative(c, "frequency_hz", 6.0), nonNegative(c, "amplitude_mm", 15.0));
  }
  if (type == "spin") {
    c.rejectUnknown({"type", "frequency_hz", "amplitude_deg"});
    const double a = nonNegative(c, "amplitude_deg", 30.0);
    if (a >= 90.0) fail(c, "amplitude_deg", "must be < 90 (the sheet would turn edge-on)");
    return Trajectory::spin(nonNegative(c, "frequency_hz", 4.0), a);
  }
  if (type == "random") {
    c.rejectUnknown({"type", "seed", "components", "max_frequency_hz", "amplitude_mm", "amplitude_deg"});
    RandomMotionSpec s;
    const int64_t seed = c.get<int64_t>("seed", 1);
    if (seed < 0) fail(c, "seed", "must be >= 0");
    s.seed = static_cast<uint64_t>(seed);
    s.components = c.get<int>("components", s.components);
    if (s.components < 1 || s.components > 64) fail(c, "components", "must be in [1, 64]");
    s.max_frequency_hz = positive(c, "max_frequency_hz", s.max_frequency_hz);
    s.amplitude_mm = vec3(c, "amplitude_mm", s.amplitude_mm);
    s.amplitude_deg = vec3(c, "amplitude_deg", s.amplitude_deg);
    for (int i = 0; i < 3; ++i) {
      if (!(s.amplitude_mm[i] >= 0)) fail(c, "amplitude_mm", "amplitudes must be >= 0");
      if (!(s.amplitude_deg[i] >= 0 && s.amplitude_deg[i] < 90)) fail(c, "amplitude_deg", "amplitudes must be in [0, 90)");
    }
    return Trajectory::smoothRandom(s);
  }
  if (type == "csv") {
    c.rejectUnknown({"type", "path"});
    const std::string path = resolvePath(c, "path", c.get<std::string>("path"));
    try {
      return Trajectory::fromCsv(path);
    } catch (const TrajectoryError& e) {
      fail(c, "path", e.what());
    }
  }
  fail(c, "type", "unknown motion '" + type + "' (expected static, circular, shake, spin, random or csv)");
}

RigConfig parseRigConfig(const Config& rig) {
  RigConfig out;
  const RigConfig def;

  const Config cam = rig.sectionOr("camera");
  const Vec3 look_at(0.0, 0.0, 600.0);
  out.camera = parseDevice(cam, def.camera, 3.5, 4.8, &look_at, true);
  out.camera_motion = parseTrajectory(cam.sectionOr("motion"));

  const Config proj = rig.sectionOr("projector");
  out.projector = parseDevice(proj, def.projector, 0.0, 0.0, nullptr, false);

  const Config plane = rig.sectionOr("plane");
  plane.rejectUnknown({"texture", "texture_encoding", "black_level", "width_mm", "content_rect_mm", "position_mm",
                    "rotation_deg", "motion"});
  out.texture_path = resolvePath(plane, "texture", plane.get<std::string>("texture", def.texture_path));
  out.texture_where = plane.where("texture");
  const std::string enc = plane.get<std::string>("texture_encoding", "srgb");
  if (enc == "srgb") out.texture_encoding = TextureEncoding::kSrgb;
  else if (enc == "linear") out.texture_encoding = TextureEncoding::kLinear;
  else fail(plane, "texture_encoding", "expected srgb or linear, got '" + enc + "'");
  out.black_level = plane.get<double>("black_level", def.black_level);
  if (!(out.black_level >= 0.0 && out.black_level < 1.0)) fail(plane, "black_level", "must be in [0, 1)");
  out.plane_width_mm = positive(plane, "width_mm", def.plane_width_mm);
  if (plane.has("content_rect_mm")) {
    const auto r = plane.get<std::vector<double>>("content_rect_mm");
    if (r.size() != 4) fail(plane, "content_rect_mm", "expected [x_mm, y_mm, width_mm, height_mm]");
    if (!(r[2] > 0 && r[3] > 0)) fail(plane, "content_rect_mm", "width and height must be > 0");
    out.content = RectMm{r[0], r[1], r[2], r[3]};
  }
  out.content_where = plane.where("content_rect_mm");
  const Vec3 rpy = vec3(plane, "rotation_deg", Vec3::Zero());
  out.plane_rest_to_world = RigidTransform{rotationFromRpyDeg(rpy[0], rpy[1], rpy[2]),
                                           vec3(plane, "position_mm", def.plane_rest_to_world.t)};
  out.plane_motion = parseTrajectory(plane.sectionOr("motion"));

  const Config r = rig.sectionOr("render");
  r.rejectUnknown({"ambient_dn", "projector_dn", "gain", "background_dn", "blur_sigma_px", "noise",
                "shot_noise_dn_per_electron", "read_noise_dn", "seed", "projector_samples"});
  RenderSettings& s = out.render;
  s.ambient_dn = nonNegative(r, "ambient_dn", s.ambient_dn);
  s.projector_dn = nonNegative(r, "projector_dn", s.projector_dn);
  s.gain = positive(r, "gain", s.gain);
  s.background_dn = nonNegative(r, "background_dn", s.background_dn);
  s.blur_sigma_px = nonNegative(r, "blur_sigma_px", s.blur_sigma_px);
  if (s.blur_sigma_px > 10.0) fail(r, "blur_sigma_px", "must be <= 10 px");
  s.noise = r.get<bool>("noise", s.noise);
  s.shot_noise_dn_per_electron = nonNegative(r, "shot_noise_dn_per_electron", s.shot_noise_dn_per_electron);
  s.read_noise_dn = nonNegative(r, "read_noise_dn", s.read_noise_dn);
  const int64_t seed = r.get<int64_t>("seed", static_cast<int64_t>(s.seed));
  if (seed < 0) fail(r, "seed", "must be >= 0");
  s.seed = static_cast<uint64_t>(seed);
  s.projector_samples = r.get<int>("projector_samples", s.projector_samples);
  if (s.projector_samples != 1 && s.projector_samples != 4) fail(r, "projector_samples", "must be 1 or 4");
  return out;
}

Scene buildScene(const RigConfig& c) {
  cv::Mat reflectance;
  try {
    reflectance = loadReflectance(c.texture_path, c.texture_encoding);
  } catch (const std::runtime_error& e) {
    throw ConfigError(c.texture_where + ": " + e.what());
  }
  // A print on paper: the darkest ink still reflects `black_level` of the
  // white paper.
  if (c.black_level > 0.0) reflectance = c.black_level + (1.0 - c.black_level) * reflectance;
  const double height_mm = c.plane_width_mm * reflectance.rows / reflectance.cols;
  const RectMm& r = c.content;
  const double eps = 1e-9;
  if (r.x_mm < -c.plane_width_mm / 2 - eps || r.y_mm < -height_mm / 2 - eps ||
      r.x_mm + r.width_mm > c.plane_width_mm / 2 + eps || r.y_mm + r.height_mm > height_mm / 2 + eps)
    throw ConfigError(c.content_where + ": the content rectangle must lie on the sheet (" +
                      formatNumber(c.plane_width_mm) + " x " + formatNumber(height_mm) +
                      " mm, centred on the origin)");
  return Scene(TexturedPlane(reflectance, c.plane_width_mm, c.content), c.plane_rest_to_world, c.camera, c.projector,
               c.plane_motion, c.camera_motion);
}

}  // namespace stickies::rig

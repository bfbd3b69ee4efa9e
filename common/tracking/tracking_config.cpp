#include "tracking/tracking_config.h"

#include <set>

namespace stickies {
namespace {


int positive(const Config& c, const std::string& key, int fallback, int max = 1 << 20) {
  const int v = c.get<int>(key, fallback);
  if (v < 1 || v > max) throw ConfigError(c.where(key) + ": must be in [1, " + std::to_string(max) + "]");
  return v;
}

double nonNegative(const Config& c, const std::string& key, double fallback) {
  const double v = c.get<double>(key, fallback);
  if (v < 0) throw ConfigError(c.where(key) + ": must be >= 0");
  return v;
}

}  // namespace

TrackingConfig parseTrackingConfig(const Config& root) {
  TrackingConfig t;
  if (root.has("fiducial_layout")) {
    try {
      t.surface.layout = FiducialLayout(root.get<std::vector<double>>("fiducial_layout"));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(root.where("fiducial_layout") + ": " + e.what());
    }
  }
  t.fiducial.layout = t.surface.layout;

  const Config s = root.sectionOr("surface");
  s.rejectUnknown({"iterations", "pixel_selection", "gain", "erosion_px", "stop_step_px", "min_pixels"});
  t.surface.iterations = positive(s, "iterations", t.surface.iterations, esm::kMaxIterations);
  t.surface.pixel_selection = s.get<bool>("pixel_selection", t.surface.pixel_selection);
  t.surface.gain = s.get<bool>("gain", t.surface.gain);
  t.surface.erosion_px = nonNegative(s, "erosion_px", t.surface.erosion_px);
  t.surface.stop_step_px = nonNegative(s, "stop_step_px", t.surface.stop_step_px);
  t.surface.min_pixels = positive(s, "min_pixels", t.surface.min_pixels);

  const Config f = root.sectionOr("fiducial");
  f.rejectUnknown({"template_size", "iterations", "low_ambient_threshold", "low_ambient_mode", "template_blur_sigma",
                    "stop_step_px", "min_pixels", "forward_iterations", "fine_divisor", "inverse_variance_weights",
                    "divisor_resample_px"});
  t.fiducial.template_size = positive(f, "template_size", t.fiducial.template_size, 512);
  if (t.fiducial.template_size < 8) throw ConfigError(f.where("template_size") + ": must be >= 8");
  t.fiducial.iterations = positive(f, "iterations", t.fiducial.iterations, esm::kMaxIterations);
  t.fiducial.low_ambient_threshold = nonNegative(f, "low_ambient_threshold", t.fiducial.low_ambient_threshold);
  if (f.has("low_ambient_mode")) {
    const std::string m = f.get<std::string>("low_ambient_mode");
    if (m == "divide_by_iplus")
      t.fiducial.low_ambient_mode = LowAmbientMode::kDivideByIPlus;
    else if (m == "gain_adapted")
      t.fiducial.low_ambient_mode = LowAmbientMode::kGainAdapted;
    else
      throw ConfigError(f.where("low_ambient_mode") + ": expected divide_by_iplus or gain_adapted, got '" + m + "'");
  }
  t.fiducial.template_blur_sigma = nonNegative(f, "template_blur_sigma", t.fiducial.template_blur_sigma);
  t.fiducial.stop_step_px = nonNegative(f, "stop_step_px", t.fiducial.stop_step_px);
  t.fiducial.min_pixels = positive(f, "min_pixels", t.fiducial.min_pixels);
  t.fiducial.fine_divisor = f.get<bool>("fine_divisor", t.fiducial.fine_divisor);
  t.fiducial.divisor_resample_px = nonNegative(f, "divisor_resample_px", t.fiducial.divisor_resample_px);
  t.fiducial.inverse_variance_weights = f.get<bool>("inverse_variance_weights", t.fiducial.inverse_variance_weights);
  t.fiducial.forward_iterations = f.get<int>("forward_iterations", t.fiducial.forward_iterations);
  if (t.fiducial.forward_iterations < 0 || t.fiducial.forward_iterations > t.fiducial.iterations)
    throw ConfigError(f.where("forward_iterations") + ": must be in [0, iterations]");

  const Config i = root.sectionOr("init");
  i.rejectUnknown({"dictionary", "marker_id", "template_size", "min_contrast", "motion_compensation",
                   "max_motion_inconsistency_px"});
  t.init.marker.dictionary = i.get<std::string>("dictionary", t.init.marker.dictionary);
  if (!isKnownArucoDictionary(t.init.marker.dictionary))
    throw ConfigError(i.where("dictionary") + ": unknown ArUco dictionary '" + t.init.marker.dictionary + "'");
  t.init.marker.marker_id = i.get<int>("marker_id", t.init.marker.marker_id);
  if (t.init.marker.marker_id < 0) throw ConfigError(i.where("marker_id") + ": must be >= 0");
  t.init.template_size = positive(i, "template_size", t.init.template_size, 1024);
  if (t.init.template_size < 8) throw ConfigError(i.where("template_size") + ": must be >= 8");
  t.init.min_contrast = nonNegative(i, "min_contrast", t.init.min_contrast);
  t.init.motion.enabled = i.get<bool>("motion_compensation", t.init.motion.enabled);
  t.init.motion.max_inconsistency_px =
      nonNegative(i, "max_motion_inconsistency_px", t.init.motion.max_inconsistency_px);

  const Config l = root.sectionOr("loss");
  l.rejectUnknown({"max_residual", "max_disagreement_px", "frames", "min_area"});
  t.loss.max_residual = nonNegative(l, "max_residual", t.loss.max_residual);
  t.loss.max_disagreement_px = nonNegative(l, "max_disagreement_px", t.loss.max_disagreement_px);
  t.loss.frames = positive(l, "frames", t.loss.frames);
  t.loss.min_area = nonNegative(l, "min_area", t.loss.min_area);

  const Config k = root.sectionOr("lock");
  k.rejectUnknown({"min_ncc", "frames"});
  t.lock.min_ncc = nonNegative(k, "min_ncc", t.lock.min_ncc);
  if (t.lock.min_ncc > 1.0) throw ConfigError(k.where("min_ncc") + ": must be in [0, 1]");
  t.lock.frames = positive(k, "frames", t.lock.frames);
  return t;
}

}  // namespace stickies

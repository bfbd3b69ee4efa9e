#include "projector_config.h"

#include "support/projector_geometry.h"
#include "util/loop_mode.h"

namespace stickies::projector {

ProjectorConfig parseProjectorConfig(const Config& root) {
  ProjectorConfig c;
  const Config p = root.sectionOr("projector");
  const support::ProjectorGeometry g = support::parseProjectorGeometry(root);
  c.limits.width_px = g.width_px;
  c.limits.height_px = g.height_px;
  c.init_rect = g.init_rect;
  c.limits.margin_px = p.get<double>("margin_px", c.limits.margin_px);
  c.limits.max_condition = p.get<double>("max_condition", c.limits.max_condition);
  if (!(c.limits.max_condition == 0 || c.limits.max_condition >= 1))
    throw ConfigError(p.where("max_condition") + ": must be >= 1 (0 = off)");
  c.limits.max_corner_step_px = p.get<double>("max_corner_step_px", c.limits.max_corner_step_px);
  if (!(c.limits.max_corner_step_px >= 0)) throw ConfigError(p.where("max_corner_step_px") + ": must be >= 0 (0 = off)");
  const bool lockstep = parseLoopMode(root) == LoopMode::kLockstep;
  c.watchdog_ms = p.get<double>("watchdog_ms", c.watchdog_ms);
  if (!(c.watchdog_ms >= 0)) throw ConfigError(p.where("watchdog_ms") + ": must be >= 0");
  c.hide_after_ms = p.get<double>("hide_after_ms", c.hide_after_ms);
  if (!(c.hide_after_ms >= 0)) throw ConfigError(p.where("hide_after_ms") + ": must be >= 0");
  c.hide_moving_after_ms = p.get<double>("hide_moving_after_ms", c.hide_moving_after_ms);
  if (!(c.hide_moving_after_ms >= 0)) throw ConfigError(p.where("hide_moving_after_ms") + ": must be >= 0");
  c.moving_px = p.get<double>("moving_px", c.moving_px);
  if (!(c.moving_px >= 0)) throw ConfigError(p.where("moving_px") + ": must be >= 0");
  c.startup_quiet_ms = p.get<double>("startup_quiet_ms", lockstep ? 0.0 : 100.0);
  if (!(c.startup_quiet_ms >= 0)) throw ConfigError(p.where("startup_quiet_ms") + ": must be >= 0");
  const Config cap = root.sectionOr("capture");
  const bool maps_reports = cap.get<std::string>("backend", "sim") == "aravis" &&
                            cap.sectionOr("aravis").get<std::string>("pattern_source", "projector_state") != "sim";
  c.state_per_report = p.get<bool>("state_per_report", maps_reports);
  // The window backend cannot say what was on the screen during an exposure
  // (docs/window-projector.md): every frame such a capture maps would be UNKNOWN.
  if (maps_reports && p.get<std::string>("backend", "sim") == "window")
    throw ConfigError(p.where("backend") + ": window reports nothing of what the display showed when, so capture." +
                      "aravis.pattern_source " +
                      cap.sectionOr("aravis").get<std::string>("pattern_source", "projector_state") +
                      " would find every exposure UNKNOWN: use the usb or sim backend, or pattern_source sim with "
                      "the sim bridge (docs/window-projector.md)");
  if (lockstep) c.watchdog_ms = c.hide_after_ms = c.hide_moving_after_ms = 0;  // wall time means nothing in lock-step
  return c;
}

}  // namespace stickies::projector

#include "window_config.h"

#include <set>

namespace stickies::projector {

WindowConfig parseWindowConfig(const Config& p) {
  WindowConfig c;
  c.projector.width = static_cast<int>(p.get<double>("width_px", c.projector.width));
  c.projector.height = static_cast<int>(p.get<double>("height_px", c.projector.height));
  const Config content = p.sectionOr("content");
  c.content_image = content.get<std::string>("image", "");
  c.content_size.width = content.get<int>("width", c.content_size.width);
  c.content_size.height = content.get<int>("height", c.content_size.height);
  if (c.content_size.width < 8 || c.content_size.height < 8 || c.content_size.width > 8192 ||
      c.content_size.height > 8192)
    throw ConfigError(content.where("width") + ": content size must be in [8, 8192]");

  const Config w = p.sectionOr("window");
  w.rejectUnknown(
      {"display", "monitor", "fullscreen", "geometry", "fps", "show", "fiducial_every", "max_scale", "drive_sim", "nice"});
  c.window.display = w.get<std::string>("display", "");
  c.window.monitor = w.get<std::string>("monitor", "");
  c.window.fullscreen = w.get<bool>("fullscreen", true);
  if (w.has("geometry")) {
    const auto g = w.get<std::vector<int>>("geometry");
    if (g.size() != 4 || g[2] < 16 || g[3] < 16 || g[2] > 16384 || g[3] > 16384)
      throw ConfigError(w.where("geometry") + ": expected [x, y, width, height], width and height in [16, 16384]");
    c.window.geometry = cv::Rect(g[0], g[1], g[2], g[3]);
  }
  c.fps = w.get<double>("fps", c.fps);
  if (!(c.fps > 0 && c.fps <= 500)) throw ConfigError(w.where("fps") + ": must be in (0, 500]");
  const std::string show = w.get<std::string>("show", "sequence");
  if (show != "sequence" && show != "average")
    throw ConfigError(w.where("show") + ": expected sequence or average, got '" + show + "'");
  c.average = show == "average";
  c.fiducial_every = w.get<int>("fiducial_every", c.fiducial_every);
  if (c.fiducial_every < 0 || c.fiducial_every > 1000)
    throw ConfigError(w.where("fiducial_every") + ": must be in [0, 1000]");
  c.max_scale = w.get<double>("max_scale", c.max_scale);
  if (!(c.max_scale >= 0 && c.max_scale <= 64)) throw ConfigError(w.where("max_scale") + ": must be in [0, 64]");
  c.drive_sim = w.get<bool>("drive_sim", false);
  c.nice = w.get<int>("nice", c.nice);
  if (c.nice < 0 || c.nice > 19) throw ConfigError(w.where("nice") + ": must be in [0, 19]");
  return c;
}

}  // namespace stickies::projector

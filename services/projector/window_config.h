#pragma once
// projector.window: where and how the window backend shows the picture.
// Every key is optional; a bad value or an unknown key is a ConfigError that
// names the file and the key.
//
//   projector:
//     width_px: 1024, height_px: 768     # the projector image (shared with the service)
//     content: {image: "", width: 512, height: 512}   # the sticky (shared with rig_sim)
//     window:
//       display: ""          # X display; "" = $DISPLAY
//       monitor: ""          # RandR monitor index ("1") or name ("HDMI-1"); "" = the primary
//       fullscreen: true     # false: a plain window at geometry
//       geometry: [0, 0, 1024, 768]   # windowed: x, y, width, height (screen px)
//       fps: 60              # refreshes per second (the display's rate)
//       show: sequence       # sequence: content with every n-th refresh F / ~F (or an init frame);
//                            # average: what a person sees from a real DMD (no flicker)
//       fiducial_every: 6    # sequence: n (1 = fiducial slots only, 0 = content only)
//       max_scale: 0         # cap on the fit (1: never enlarge); 0 = fit the window
//       drive_sim: false     # also forward every command to stickies-rig-sim (sim backend)
//       nice: 10             # the refresh thread's nice value, 0..19: the loop's processes come first
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "util/config.h"
#include "window_x11.h"

namespace stickies::projector {

struct WindowConfig {
  X11WindowSettings window;
  cv::Size projector{1024, 768};
  std::string content_image;  ///< "" = the generated test card
  cv::Size content_size{512, 512};
  double fps = 60.0;
  bool average = false;  ///< show: average
  int fiducial_every = 6;
  double max_scale = 0.0;
  bool drive_sim = false;
  int nice = 10;
};

/// Reads the projector section's window keys (and the shared size/content keys).
WindowConfig parseWindowConfig(const Config& projector_section);

}  // namespace stickies::projector

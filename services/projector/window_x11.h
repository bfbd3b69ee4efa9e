#pragma once
// One X11 window that shows greyscale pictures: fullscreen on a chosen
// monitor (RandR 1.5 monitors; an override-redirect window over the
// monitor's rectangle, so no window manager is needed and none decorates it)
// or a plain window at a given geometry. Pictures go through MIT-SHM when the
// server is local, XPutImage otherwise. Not thread-safe: one thread uses it
// (the window projector's refresh thread).
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace stickies::projector {

struct X11WindowSettings {
  std::string display;               ///< X display name; "" = $DISPLAY
  std::string monitor;               ///< RandR monitor: index ("0", "1") or name ("HDMI-1"); "" = the primary
  bool fullscreen = true;            ///< false: a managed window at `geometry`
  std::optional<cv::Rect> geometry;  ///< windowed: position and size, screen px (default 1024x768+0+0)
  std::string title = "stickies projector";
};

class X11Window {
 public:
  /// Opens the display and maps the window. Throws std::runtime_error with
  /// one line that says what is wrong (no display, no such monitor and the
  /// ones there are, a visual that is not 24-bit TrueColor).
  explicit X11Window(const X11WindowSettings& s);
  ~X11Window();
  X11Window(const X11Window&) = delete;
  X11Window& operator=(const X11Window&) = delete;

  /// The drawable area, window px.
  cv::Size size() const;
  /// Shows `gray` (CV_8UC1 of size()) and waits until the server has taken
  /// it (so the next call may reuse the buffer).
  void show(const cv::Mat& gray);
  /// Handles pending events (expose: shown again); false once the window
  /// was closed by the user.
  bool pumpEvents();
  /// "display :87, monitor 0 'screen' 1024x768+0+0, fullscreen, MIT-SHM".
  std::string describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stickies::projector

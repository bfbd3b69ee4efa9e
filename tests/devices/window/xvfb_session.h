#pragma once
// Test helpers for the window projector: an Xvfb server on a free display
// (Xvfb -displayfd picks the number, so parallel tests never collide), child
// processes with their output in a log file, and screenshots of the root
// window through XGetImage (a request the server serves between two of the
// projector's picture uploads, so a screenshot is never torn).
#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace stickies::test {

/// A child process (fork + execv), stdout and stderr to `log`; SIGTERM, then
/// SIGKILL, when it is destroyed still running.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::filesystem::path& log,
        const std::vector<std::string>& env = {});
  /// Adopts a process forked by the caller.
  explicit Child(pid_t adopted) : pid_(adopted) {}
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  pid_t pid() const { return pid_; }
  /// True once it exited; `status` then holds waitpid's status.
  bool exited();
  int status() const { return status_; }
  /// SIGTERM, wait up to `timeout_s`, then SIGKILL; returns waitpid's status.
  int stop(double timeout_s = 5.0);

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = -1;
};

/// Throws std::runtime_error (with the reason) when a tool is missing, the
/// server does not start, or a screenshot fails.
class XvfbSession {
 public:
  XvfbSession(cv::Size screen, const std::filesystem::path& work);
  const std::string& display() const { return display_; }
  cv::Size screen() const { return screen_; }
  /// The root window as greyscale (the green channel; the projector's
  /// pictures are grey, R = G = B), CV_8UC1 of screen().
  cv::Mat screenshot();
  /// True when a top-level window named `title` is mapped.
  bool hasWindow(const std::string& title);
  /// Defines a RandR 1.5 monitor `name` over `rect` (screen px), without an
  /// output, as `xrandr --setmonitor NAME WxH+X+Y none` does: a second
  /// "monitor" on one Xvfb screen.
  void addMonitor(const std::string& name, const cv::Rect& rect);
  /// Stops the server (a display that goes away under its clients).
  void stop() { server_->stop(); }

 private:
  cv::Size screen_;
  std::string display_;
  std::unique_ptr<Child> server_;
};

/// Full path of `tool` on PATH, or "" when it is not there.
std::string findTool(const std::string& tool);

}  // namespace stickies::test

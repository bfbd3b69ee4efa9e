#include "xvfb_session.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <thread>

// X headers last: they define None, Status, True, ... as macros.
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/extensions/Xrandr.h>

namespace stickies::test {
namespace fs = std::filesystem;

std::string findTool(const std::string& tool) {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= p.size()) {
    const size_t end = p.find(':', start);
    const fs::path cand = fs::path(p.substr(start, end == std::string::npos ? std::string::npos : end - start)) / tool;
    if (access(cand.c_str(), X_OK) == 0) return cand.string();
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

Child::Child(const std::vector<std::string>& argv, const fs::path& log, const std::vector<std::string>& env) {
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the test (a ctest timeout kills it)
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    for (const std::string& e : env) putenv(const_cast<char*>(e.c_str()));
    std::vector<char*> a;
    for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    perror("execv");
    _exit(127);
  }
}

Child::~Child() {
  if (!exited()) stop();
}

bool Child::exited() {
  if (exited_ || pid_ <= 0) return true;
  if (waitpid(pid_, &status_, WNOHANG) == pid_) exited_ = true;
  return exited_;
}

int Child::stop(double timeout_s) {
  if (exited()) return status_;
  kill(pid_, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!exited() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (!exited()) {
    kill(pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
    exited_ = true;
  }
  return status_;
}

XvfbSession::XvfbSession(cv::Size screen, const fs::path& work) : screen_(screen) {
  const std::string xvfb = findTool("Xvfb");
  if (xvfb.empty()) throw std::runtime_error("Xvfb not found; run scripts/setup (package xvfb)");
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  // The child inherits the write end as fd 3 for -displayfd.
  const std::string geometry = std::to_string(screen.width) + "x" + std::to_string(screen.height) + "x24";
  {
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      const int log = open((work / "xvfb.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (log >= 0) dup2(log, 1), dup2(log, 2);
      dup2(fds[1], 3);
      // -noreset: the server keeps its state (RandR monitors) when its last
      // client disconnects, e.g. between two screenshots.
      execl(xvfb.c_str(), xvfb.c_str(), "-displayfd", "3", "-screen", "0", geometry.c_str(), "-nolisten", "tcp",
            "-noreset", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    server_ = std::unique_ptr<Child>(new Child(pid));
  }
  std::string digits;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < until) {
    pollfd p{fds[0], POLLIN, 0};
    if (poll(&p, 1, 100) > 0) {
      char buf[32];
      const ssize_t n = read(fds[0], buf, sizeof buf);
      if (n <= 0) break;
      for (ssize_t i = 0; i < n; ++i)
        if (buf[i] >= '0' && buf[i] <= '9') digits += buf[i];
      if (n > 0 && buf[n - 1] == '\n') break;
    }
    if (server_->exited()) break;
  }
  close(fds[0]);
  if (digits.empty()) throw std::runtime_error("Xvfb did not report a display within 20 s (see xvfb.log)");
  display_ = ":" + digits;
}

cv::Mat XvfbSession::screenshot() {
  Display* d = XOpenDisplay(display_.c_str());
  if (!d) throw std::runtime_error("screenshot: cannot open " + display_);
  XImage* img = XGetImage(d, DefaultRootWindow(d), 0, 0, static_cast<unsigned>(screen_.width),
                          static_cast<unsigned>(screen_.height), AllPlanes, ZPixmap);
  if (!img) {
    XCloseDisplay(d);
    throw std::runtime_error("screenshot: XGetImage failed");
  }
  cv::Mat out(screen_, CV_8UC1);
  for (int y = 0; y < screen_.height; ++y)
    for (int x = 0; x < screen_.width; ++x)
      out.at<uint8_t>(y, x) = static_cast<uint8_t>((XGetPixel(img, x, y) & img->green_mask) >> 8);
  XDestroyImage(img);
  XCloseDisplay(d);
  return out;
}

void XvfbSession::addMonitor(const std::string& name, const cv::Rect& rect) {
  Display* d = XOpenDisplay(display_.c_str());
  if (!d) throw std::runtime_error("addMonitor: cannot open " + display_);
  XRRMonitorInfo* m = XRRAllocateMonitor(d, 0);
  m->name = XInternAtom(d, name.c_str(), False);
  m->primary = False;
  m->automatic = False;
  m->x = rect.x, m->y = rect.y, m->width = rect.width, m->height = rect.height;
  m->mwidth = rect.width / 4, m->mheight = rect.height / 4;  // ~100 dpi; only the px matter here
  XRRSetMonitor(d, DefaultRootWindow(d), m);
  XSync(d, False);
  XFree(m);
  XCloseDisplay(d);
}

bool XvfbSession::hasWindow(const std::string& title) {
  Display* d = XOpenDisplay(display_.c_str());
  if (!d) return false;
  Window root = 0, parent = 0, *kids = nullptr;
  unsigned n = 0;
  bool found = false;
  if (XQueryTree(d, DefaultRootWindow(d), &root, &parent, &kids, &n)) {
    for (unsigned i = 0; i < n && !found; ++i) {
      char* name = nullptr;
      XWindowAttributes a;
      if (XFetchName(d, kids[i], &name) && name) {
        found = title == name && XGetWindowAttributes(d, kids[i], &a) && a.map_state == IsViewable;
        XFree(name);
      }
    }
    if (kids) XFree(kids);
  }
  XCloseDisplay(d);
  return found;
}

}  // namespace stickies::test

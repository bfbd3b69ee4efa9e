#include "window_x11.h"

#include <sys/ipc.h>
#include <sys/shm.h>

#include <cstdlib>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

// X headers last: they define None, Status, True, ... as macros.
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/extensions/XShm.h>
#include <X11/extensions/Xrandr.h>

namespace stickies::projector {
namespace {

// Xlib reports protocol errors through a process-wide handler whose default
// exits the process; ours logs them (rate-limited) and remembers the last
// one, so that a refused MIT-SHM attach falls back to XPutImage.
int g_last_error = 0;
int g_errors_logged = 0;
int onXError(Display* d, XErrorEvent* e) {
  g_last_error = e->error_code;
  if (g_errors_logged++ < 10) {
    char text[128];
    XGetErrorText(d, e->error_code, text, sizeof text);
    spdlog::warn("projector: window: X error: {} (request {})", text, static_cast<int>(e->request_code));
  }
  return 0;
}
// A lost connection cannot be resumed (Xlib exits after this handler
// anyway): one clear line, then exit 1 so that the supervisor restarts us.
int onXIoError(Display*) {
  spdlog::error("projector: window: lost the connection to the X display; exiting");
  spdlog::default_logger()->flush();
  std::_Exit(1);
}

struct Monitor {
  std::string name;
  cv::Rect rect;
  bool primary = false;
};

std::vector<Monitor> listMonitors(Display* d) {
  std::vector<Monitor> out;
  int ev = 0, err = 0, major = 0, minor = 0;
  if (XRRQueryExtension(d, &ev, &err) && XRRQueryVersion(d, &major, &minor) && (major > 1 || minor >= 5)) {
    int n = 0;
    XRRMonitorInfo* m = XRRGetMonitors(d, DefaultRootWindow(d), True, &n);
    for (int i = 0; i < n; ++i) {
      char* name = XGetAtomName(d, m[i].name);
      out.push_back({name ? name : "?", cv::Rect(m[i].x, m[i].y, m[i].width, m[i].height), m[i].primary != 0});
      if (name) XFree(name);
    }
    if (m) XRRFreeMonitors(m);
  }
  if (out.empty()) {  // no RandR 1.5: the whole screen is the one monitor
    const int s = DefaultScreen(d);
    out.push_back({"screen", cv::Rect(0, 0, DisplayWidth(d, s), DisplayHeight(d, s)), true});
  }
  return out;
}

std::string listText(const std::vector<Monitor>& ms) {
  std::string t;
  for (size_t i = 0; i < ms.size(); ++i)
    t += (i ? ", " : "") + std::to_string(i) + " '" + ms[i].name + "' " + std::to_string(ms[i].rect.width) + "x" +
         std::to_string(ms[i].rect.height) + "+" + std::to_string(ms[i].rect.x) + "+" + std::to_string(ms[i].rect.y);
  return t;
}

size_t pickMonitor(const std::vector<Monitor>& ms, const std::string& want) {
  if (want.empty()) {
    for (size_t i = 0; i < ms.size(); ++i)
      if (ms[i].primary) return i;
    return 0;
  }
  for (size_t i = 0; i < ms.size(); ++i)
    if (ms[i].name == want) return i;
  char* end = nullptr;
  const long idx = std::strtol(want.c_str(), &end, 10);
  if (end && *end == '\0' && idx >= 0 && static_cast<size_t>(idx) < ms.size()) return static_cast<size_t>(idx);
  throw std::runtime_error("no monitor '" + want + "' on this display (monitors: " + listText(ms) + ")");
}

}  // namespace

struct X11Window::Impl {
  Display* dpy = nullptr;
  Window win = 0;
  GC gc = nullptr;
  XImage* image = nullptr;
  XShmSegmentInfo shm{};
  bool use_shm = false;
  bool shown_once = false;
  cv::Mat last, diff;  ///< the picture on screen (CV_8UC1), to send only what changed
  Atom wm_delete = 0;
  cv::Size size;
  std::string description;

  ~Impl() {
    if (!dpy) return;
    if (image) {
      if (use_shm) {
        XShmDetach(dpy, &shm);
        XSync(dpy, False);
        shmdt(shm.shmaddr);
        image->data = nullptr;
      }
      XDestroyImage(image);  // frees data we malloc'ed (non-shm)
    }
    if (gc) XFreeGC(dpy, gc);
    if (win) XDestroyWindow(dpy, win);
    XCloseDisplay(dpy);
  }

  void createImage(Visual* visual, int depth) {
    int major = 0, minor = 0;
    Bool pixmaps = False;
    const char* name = DisplayString(dpy);
    const bool local = name && name[0] == ':';
    if (local && XShmQueryVersion(dpy, &major, &minor, &pixmaps)) {
      image = XShmCreateImage(dpy, visual, static_cast<unsigned>(depth), ZPixmap, nullptr, &shm,
                              static_cast<unsigned>(size.width), static_cast<unsigned>(size.height));
      if (image) {
        shm.shmid = shmget(IPC_PRIVATE, static_cast<size_t>(image->bytes_per_line) * image->height, IPC_CREAT | 0600);
        if (shm.shmid >= 0) {
          shm.shmaddr = image->data = static_cast<char*>(shmat(shm.shmid, nullptr, 0));
          shm.readOnly = False;
          g_last_error = 0;
          const bool attached = shm.shmaddr != reinterpret_cast<char*>(-1) && XShmAttach(dpy, &shm);
          XSync(dpy, False);
          shmctl(shm.shmid, IPC_RMID, nullptr);  // freed once both sides detach
          if (attached && g_last_error == 0) {
            use_shm = true;
            return;
          }
          if (shm.shmaddr != reinterpret_cast<char*>(-1)) shmdt(shm.shmaddr);
        }
        image->data = nullptr;
        XDestroyImage(image);
        image = nullptr;
      }
    }
    const size_t bytes = static_cast<size_t>(size.width) * size.height * 4;
    char* data = static_cast<char*>(std::malloc(bytes));
    if (!data) throw std::runtime_error("out of memory for the window's image");
    image = XCreateImage(dpy, visual, static_cast<unsigned>(depth), ZPixmap, 0, data,
                         static_cast<unsigned>(size.width), static_cast<unsigned>(size.height), 32, 0);
    if (!image) {
      std::free(data);
      throw std::runtime_error("XCreateImage failed");
    }
  }

  void put(const cv::Rect& r) {
    if (r.empty()) return;
    const auto w = static_cast<unsigned>(r.width), h = static_cast<unsigned>(r.height);
    if (use_shm) {
      XShmPutImage(dpy, win, gc, image, r.x, r.y, r.x, r.y, w, h, False);
    } else {
      XPutImage(dpy, win, gc, image, r.x, r.y, r.x, r.y, w, h);
    }
    XSync(dpy, False);  // the server has read the buffer: it may be rewritten
  }
};

X11Window::X11Window(const X11WindowSettings& s) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const char* env = std::getenv("DISPLAY");
  const std::string name = !s.display.empty() ? s.display : (env ? env : "");
  if (name.empty()) throw std::runtime_error("no X display: DISPLAY is not set and projector.window.display is empty");
  XSetErrorHandler(onXError);
  XSetIOErrorHandler(onXIoError);
  m.dpy = XOpenDisplay(name.c_str());
  if (!m.dpy) throw std::runtime_error("cannot open X display '" + name + "'");
  const int screen = DefaultScreen(m.dpy);
  Visual* visual = DefaultVisual(m.dpy, screen);
  const int depth = DefaultDepth(m.dpy, screen);
  if (visual->c_class != TrueColor || depth < 24 || visual->red_mask != 0xff0000 || visual->green_mask != 0xff00 ||
      visual->blue_mask != 0xff)
    throw std::runtime_error("X display '" + name + "': the default visual is not 24-bit TrueColor (depth " +
                             std::to_string(depth) + ")");

  cv::Rect rect;
  std::string where;
  if (s.fullscreen) {
    const std::vector<Monitor> ms = listMonitors(m.dpy);
    const size_t i = pickMonitor(ms, s.monitor);
    rect = ms[i].rect;
    where = "monitor " + std::to_string(i) + " '" + ms[i].name + "'";
  } else {
    rect = s.geometry.value_or(cv::Rect(0, 0, 1024, 768));
    where = "window";
  }
  m.size = rect.size();

  XSetWindowAttributes a{};
  a.background_pixel = BlackPixel(m.dpy, screen);
  a.override_redirect = s.fullscreen ? True : False;  // fullscreen: no window manager in the way
  a.event_mask = ExposureMask | StructureNotifyMask | KeyPressMask;
  m.win = XCreateWindow(m.dpy, RootWindow(m.dpy, screen), rect.x, rect.y, static_cast<unsigned>(rect.width),
                        static_cast<unsigned>(rect.height), 0, depth, InputOutput, visual,
                        CWBackPixel | CWOverrideRedirect | CWEventMask, &a);
  XStoreName(m.dpy, m.win, s.title.c_str());
  XSizeHints hints{};
  hints.flags = PPosition | PSize | PMinSize | PMaxSize;
  hints.x = rect.x, hints.y = rect.y;
  hints.width = hints.min_width = hints.max_width = rect.width;
  hints.height = hints.min_height = hints.max_height = rect.height;
  XSetWMNormalHints(m.dpy, m.win, &hints);
  m.wm_delete = XInternAtom(m.dpy, "WM_DELETE_WINDOW", False);
  XSetWMProtocols(m.dpy, m.win, &m.wm_delete, 1);
  if (s.fullscreen) {  // no cursor over the picture
    static char empty[1] = {0};
    XColor black{};
    const Pixmap p = XCreateBitmapFromData(m.dpy, m.win, empty, 1, 1);
    const Cursor c = XCreatePixmapCursor(m.dpy, p, p, &black, &black, 0, 0);
    XDefineCursor(m.dpy, m.win, c);
    XFreeCursor(m.dpy, c);
    XFreePixmap(m.dpy, p);
  }
  m.gc = XCreateGC(m.dpy, m.win, 0, nullptr);
  m.createImage(visual, depth);
  m.last.create(m.size, CV_8UC1);
  XMapRaised(m.dpy, m.win);
  XSync(m.dpy, False);
  m.description = "display " + name + ", " + where + " " + std::to_string(rect.width) + "x" +
                  std::to_string(rect.height) + "+" + std::to_string(rect.x) + "+" + std::to_string(rect.y) +
                  (s.fullscreen ? ", fullscreen" : ", windowed") + (m.use_shm ? ", MIT-SHM" : ", XPutImage");
}

X11Window::~X11Window() = default;

cv::Size X11Window::size() const { return impl_->size; }

void X11Window::show(const cv::Mat& gray) {
  Impl& m = *impl_;
  CV_Assert(gray.type() == CV_8UC1 && gray.size() == m.size);
  // Only the rectangle that changed is converted and sent: a tracked quad
  // covers a fraction of the screen, and the X server's copy is CPU time
  // taken from the loop on a small machine.
  cv::Rect changed(cv::Point(0, 0), m.size);
  if (m.shown_once) {
    cv::absdiff(gray, m.last, m.diff);
    changed = cv::boundingRect(m.diff);
  }
  if (changed.empty()) return;
  cv::Mat bgra(m.size, CV_8UC4, m.image->data, static_cast<size_t>(m.image->bytes_per_line));
  cv::cvtColor(gray(changed), bgra(changed), cv::COLOR_GRAY2BGRA);
  gray(changed).copyTo(m.last(changed));
  m.put(changed);
  m.shown_once = true;
}

bool X11Window::pumpEvents() {
  Impl& m = *impl_;
  bool alive = true, expose = false;
  while (XPending(m.dpy) > 0) {
    XEvent e;
    XNextEvent(m.dpy, &e);
    if (e.type == Expose) expose = true;
    if (e.type == ClientMessage && static_cast<Atom>(e.xclient.data.l[0]) == m.wm_delete) alive = false;
    if (e.type == DestroyNotify) alive = false;
  }
  if (expose && m.shown_once && alive) m.put(cv::Rect(cv::Point(0, 0), m.size));  // still in the image buffer
  return alive;
}

std::string X11Window::describe() const { return impl_->description; }

}  // namespace stickies::projector

// stickies-projector with projector.backend=window under Xvfb: commands go
// in over LCM, screenshots of the display are compared with the pictures the
// pure drawing code (common/display) renders for the same state.
//
//   stickies-window-projector-test CASE --projector BIN --work DIR --port P
//
// Cases:
//   track        a TRACK command: every screenshot is the content warp, F or
//                ~F (sequence at 10 Hz, fiducial every 2nd refresh), all three
//                are seen, the lit areas end at the commanded corners
//   bad_command  then a command the projector's check rejects: the window
//                keeps the last good fiducial and hides its content (a refused
//                TRACK says the loop is off, docs/supervision.md)
//   blank        then BLANK: the screen is black
//   init         no command: the start-up init frames at projector.init_rect_px
//   average      show: average: the time-averaged picture, static
//   bad_setup    no X display, a bad window key: a clear line, non-zero exit
//   monitor      fullscreen on monitor RIGHT of two RandR monitors on one
//                2048 x 768 screen: the picture on the right, black on the left
//   display_lost the X server goes away under the running projector: one
//                line, exit 1 (the supervisor restarts it)
//   demo_loop    configs/sim.yaml + window_demo.yaml under the supervisor (lock-step,
//                1 s): the window backend drives rig_sim too, so the loop
//                closes with the bounds of loop.circular, and the window
//                shows pictures meanwhile (needs --bin, the loop's binaries)
//
// The screen (1280 x 960) is larger than the projector (1024 x 768), so the
// placement (scale 1.25, nearest neighbour) is checked as well.
// Tolerances: a screenshot matches an expected picture when its mean
// absolute difference is <= 0.5 grey levels and at most 0.05% of the pixels
// differ by more than 64 (the same picture shifted by 3 projector px fails
// this, checked in `track`); a corner check passes when the lit area reaches
// each commanded corner within 1.5 screen px and nothing is lit farther than
// 1.5 px outside the commanded quad.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <thread>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sys/wait.h>

#include "display/projector_picture.h"
#include "display/window_placement.h"
#include "geometry/homography.h"
#include "rig/content.h"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "support/convert.h"
#include "xvfb_session.h"

namespace fs = std::filesystem;
using namespace stickies;
using Clock = std::chrono::steady_clock;

namespace {

const cv::Size kProjector(1024, 768), kScreen(1280, 960);
const Quad kInitRect = rectQuad(351.5, 223.5, 320, 320);
constexpr double kMeanTol = 0.5, kBadPixelTol = 0.0005, kCornerTol = 1.5;

/// Thrown, not exit(): unwinding stops the projector and Xvfb of the case
/// (a child left behind on the same LCM port would answer the next run).
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};
[[noreturn]] void fail(const std::string& why) { throw Failure(why); }

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Diff {
  double mean = 1e9;
  double bad_fraction = 1.0;
  bool ok() const { return mean <= kMeanTol && bad_fraction <= kBadPixelTol; }
};
Diff compare(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  Diff r;
  r.mean = cv::mean(d)[0];
  r.bad_fraction = cv::countNonZero(d > 64) / static_cast<double>(d.total());
  return r;
}

/// The lit area of `mask` ends at `quad` (screen px): it reaches every
/// corner and nothing lies outside. Returns the worst distances.
struct CornerResult {
  double corner_err = 0, outside = 0;
};
CornerResult cornerCheck(const cv::Mat& mask, const Quad& quad) {
  std::vector<cv::Point2f> poly;
  for (const Vec2& p : quad) poly.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  std::vector<cv::Point> lit;
  cv::findNonZero(mask, lit);
  if (lit.empty()) fail("corner check: nothing lit");
  CornerResult r;
  for (const Vec2& c : quad) {
    double best = 1e9;
    for (const cv::Point& p : lit) best = std::min(best, std::hypot(p.x - c.x(), p.y - c.y()));
    r.corner_err = std::max(r.corner_err, best);
  }
  for (const cv::Point& p : lit)
    r.outside = std::max(r.outside, -cv::pointPolygonTest(poly, cv::Point2f(static_cast<float>(p.x), static_cast<float>(p.y)), true));
  return r;
}

struct Args {
  std::string test, projector, bin, source;
  fs::path work;
  int port = 7840;
};

class Harness {
 public:
  explicit Harness(const Args& a, const std::string& extra_window_yaml = "")
      : args_(a),
        work_((fs::create_directories(a.work / a.test), a.work / a.test)),
        url_("udpm://239.255.76.67:" + std::to_string(a.port) + "?ttl=0"),
        lcm_(url_),
        renderer_(kProjector, rig::makeTestCard({512, 512})),
        placement_(display::fitPlacement(kProjector, kScreen)) {
    if (!lcm_.good()) fail("LCM " + url_ + " did not open");
    lcm_.subscribe("STICKIES_PROJECTOR_STATE", &Harness::onState, this);
    writeConfig(extra_window_yaml);
  }

  void startXvfb(cv::Size screen = kScreen) { xvfb_ = std::make_unique<test::XvfbSession>(screen, work_); }
  test::XvfbSession& xvfb() { return *xvfb_; }
  void stopXvfb() { xvfb_->stop(); }

  void startProjector() {
    projector_ = std::make_unique<test::Child>(
        std::vector<std::string>{args_.projector, "--config", (work_ / "config.yaml").string()}, work_ / "projector.log",
        std::vector<std::string>{"DISPLAY=" + xvfb_->display()});
    // Up: it announces its start-up state (INIT) on STICKIES_PROJECTOR_STATE
    // every 0.5 s once the backend (the window) is there.
    waitState([](const projector_state_t&) { return true; }, 20, "the projector's first state");
    if (!xvfb_->hasWindow("stickies projector")) fail("no 'stickies projector' window on " + xvfb_->display());
  }

  void publish(const projector_cmd_t& c) { lcm_.publish("STICKIES_PROJECTOR_CMD", &c); }

  /// Publishes `c` every 0.2 s until a state satisfies `pred` (UDP may drop one).
  template <typename Pred>
  void sendUntil(const projector_cmd_t& c, Pred pred, const std::string& what) {
    const auto t0 = Clock::now();
    while (secondsSince(t0) < 15) {
      publish(c);
      const auto t1 = Clock::now();
      while (secondsSince(t1) < 0.2) {
        lcm_.handleTimeout(20);
        if (have_state_ && pred(state_)) return;
      }
    }
    fail("no projector state with " + what + " within 15 s\n" + projectorLog());
  }

  /// The backend has the command; the window shows it from its next
  /// refresh on (1 / fps = 0.1 s later on an idle machine; the refresh
  /// thread runs at nice 10, so later when the machine is busy). Waits until
  /// a screenshot matches one of `candidates`; fails after `timeout_s`.
  void awaitPicture(const std::vector<std::pair<std::string, cv::Mat>>& candidates, const std::string& label,
                    double timeout_s = 10) {
    const auto t0 = Clock::now();
    Diff closest;
    while (secondsSince(t0) < timeout_s) {
      const cv::Mat shot = xvfb_->screenshot();
      for (const auto& [name, img] : candidates) {
        const Diff d = compare(shot, img);
        if (d.ok()) {
          std::cout << label << ": the picture is on screen " << secondsSince(t0) << " s after the state" << std::endl;
          return;
        }
        if (d.mean < closest.mean) closest = d;
      }
      lcm_.handleTimeout(20);
    }
    fail(label + ": the expected picture did not appear within " + std::to_string(timeout_s) +
         " s (closest: mean abs diff " + std::to_string(closest.mean) + ")\n" + projectorLog());
  }

  template <typename Pred>
  void waitState(Pred pred, double timeout_s, const std::string& what) {
    const auto t0 = Clock::now();
    while (secondsSince(t0) < timeout_s) {
      if (projector_ && projector_->exited()) fail("the projector exited\n" + projectorLog());
      lcm_.handleTimeout(50);
      if (have_state_ && pred(state_)) return;
    }
    fail("waited " + std::to_string(timeout_s) + " s for " + what + "\n" + projectorLog());
  }

  /// Screenshots every ~`interval_s` for `duration_s` (LCM handled meanwhile).
  std::vector<cv::Mat> shots(double duration_s, double interval_s = 0.07) {
    std::vector<cv::Mat> out;
    const auto t0 = Clock::now();
    while (secondsSince(t0) < duration_s) {
      out.push_back(xvfb_->screenshot());
      lcm_.handleTimeout(static_cast<int>(interval_s * 1000));
    }
    if (projector_->exited()) fail("the projector exited\n" + projectorLog());
    return out;
  }

  /// The expected screen for pattern `k` in state `s`.
  cv::Mat expected(rig::PatternKind k, const rig::ShownState& s, bool average = false) {
    cv::Mat screen;
    display::placeInto(average ? renderer_.drawAverage(s) : renderer_.draw(k, s), placement_, kScreen, screen);
    return screen;
  }

  /// Every shot matches one of `candidates` (by name); returns how often each matched.
  std::map<std::string, int> classify(const std::vector<cv::Mat>& shots,
                                      const std::vector<std::pair<std::string, cv::Mat>>& candidates,
                                      const std::string& label) {
    std::map<std::string, int> seen;
    double worst = 0;
    for (size_t i = 0; i < shots.size(); ++i) {
      std::string best;
      Diff bd;
      for (const auto& [name, img] : candidates) {
        const Diff d = compare(shots[i], img);
        if (d.mean < bd.mean) bd = d, best = name;
      }
      if (!bd.ok()) {
        const fs::path p = work_ / (label + "_unmatched.png");
        cv::imwrite(p.string(), shots[i]);
        fail(label + ": screenshot " + std::to_string(i) + " matches none of the expected pictures (closest '" + best +
             "': mean abs diff " + std::to_string(bd.mean) + ", " + std::to_string(100 * bd.bad_fraction) +
             "% pixels off by > 64); saved " + p.string());
      }
      worst = std::max(worst, bd.mean);
      if (!seen.count(best)) cv::imwrite((work_ / (label + "_" + best + ".png")).string(), shots[i]);
      ++seen[best];
    }
    std::cout << label << ": " << shots.size() << " screenshots:";
    for (const auto& [k, n] : seen) std::cout << " " << k << " " << n;
    std::cout << " (worst mean abs diff to its match " << worst << ")" << std::endl;
    return seen;
  }

  /// classify() for at least `min_s`, then on until every picture of
  /// `required` was seen (at most `max_s`): a busy machine takes fewer
  /// screenshots, and a fixed count could miss a 1-in-4 refresh by chance.
  std::map<std::string, int> classifyUntilSeen(const std::vector<std::pair<std::string, cv::Mat>>& candidates,
                                               const std::string& label, const std::vector<std::string>& required,
                                               double min_s = 3, double max_s = 12) {
    const auto t0 = Clock::now();
    std::map<std::string, int> seen = classify(shots(min_s), candidates, label);
    auto missing = [&] {
      for (const std::string& k : required)
        if (!seen[k]) return k;
      return std::string();
    };
    while (!missing().empty() && secondsSince(t0) < max_s)
      for (const auto& [k, n] : classify(shots(1.0), candidates, label)) seen[k] += n;
    if (!missing().empty())
      fail(label + ": no screenshot showed " + missing() + " in " + std::to_string(max_s) + " s");
    return seen;
  }

  const display::Placement& placement() const { return placement_; }
  const projector_state_t& state() const { return state_; }
  const fs::path& work() const { return work_; }
  test::Child& projector() { return *projector_; }
  const std::string& display() const { return xvfb_->display(); }
  cv::Mat screenshot() { return xvfb_->screenshot(); }

  std::string projectorLog() const {
    std::ifstream f(work_ / "projector.log");
    return std::string(std::istreambuf_iterator<char>(f), {});
  }

 private:
  void writeConfig(const std::string& extra) {
    std::ofstream f(work_ / "config.yaml");
    f << "lcm:\n  url: " << url_ << "\n  bulk_url: udpm://239.255.76.67:" << args_.port + 1 << "?ttl=0\n"
      << "rig: {clock: lockstep}   # watchdog off\n"
      << "projector:\n  backend: window\n  width_px: 1024\n  height_px: 768\n"
      << "  init_rect_px: [351.5, 223.5, 320, 320]\n"
      << "  window:\n    fps: 10\n    fiducial_every: 2\n"
      << extra;
  }
  void onState(const lcm::ReceiveBuffer*, const std::string&, const projector_state_t* m) {
    state_ = *m;
    have_state_ = true;
  }

  Args args_;
  fs::path work_;
  std::string url_;
  lcm::LCM lcm_;
  display::PictureRenderer renderer_;
  display::Placement placement_;
  std::unique_ptr<test::XvfbSession> xvfb_;
  std::unique_ptr<test::Child> projector_;
  projector_state_t state_{};
  bool have_state_ = false;
};

// A perspective quad well inside the projector image.
const Quad kQuad = {Vec2(300, 200), Vec2(700, 230), Vec2(680, 560), Vec2(320, 600)};

projector_cmd_t trackCommand(int64_t seq, const Quad& q) {
  projector_cmd_t c{};
  c.seq = seq;
  c.mode = projector_cmd_t::MODE_TRACK;
  c.request_id = -1;
  support::fromQuad(q, c.fiducial_corners);
  support::fromQuad(q, c.goal_corners);
  support::fromMat3(*homographyFrom4(unitSquare(), q), c.content_h);
  support::fromQuad(kInitRect, c.init_rect);
  return c;
}

rig::ShownState trackState(const Quad& q) {
  rig::ShownState s;
  s.mode = rig::ProjectorMode::kTrack;
  s.fiducial = q;
  s.content_h = *homographyFrom4(unitSquare(), q);
  return s;
}

Quad shifted(const Quad& q, double dx) {
  Quad out = q;
  for (Vec2& p : out) p.x() += dx;
  return out;
}

std::vector<std::pair<std::string, cv::Mat>> trackPictures(Harness& h, const Quad& q) {
  const rig::ShownState s = trackState(q);
  return {{"content", h.expected(rig::PatternKind::kContent, s)},
          {"F", h.expected(rig::PatternKind::kF, s)},
          {"notF", h.expected(rig::PatternKind::kNotF, s)}};
}

/// Starts everything, shows kQuad, checks the three pictures and the corners.
void runTrack(Harness& h) {
  h.startXvfb();
  h.startProjector();
  h.sendUntil(trackCommand(10, kQuad), [](const projector_state_t& s) { return s.cmd_seq == 10; }, "cmd_seq 10");
  const auto pics = trackPictures(h, kQuad);
  h.awaitPicture(pics, "track");
  h.classifyUntilSeen(pics, "track", {"content", "F", "notF"});

  // The comparison sees a 3 px misplacement.
  const cv::Mat shotF = cv::imread((h.work() / "track_F.png").string(), cv::IMREAD_GRAYSCALE);
  const Diff off = compare(shotF, h.expected(rig::PatternKind::kF, trackState(shifted(kQuad, 3))));
  std::cout << "track: F against F shifted by 3 projector px: mean " << off.mean << ", " << 100 * off.bad_fraction
            << "% pixels off" << std::endl;
  if (off.ok()) fail("track: a 3 px shift passes the comparison (tolerance too loose)");

  // Corners: F and ~F together light the whole fiducial quad; the content
  // (test card with a lit border) fills the same quad.
  const Quad want = display::toWindow(h.placement(), kQuad);
  const cv::Mat shotNotF = cv::imread((h.work() / "track_notF.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat shotC = cv::imread((h.work() / "track_content.png").string(), cv::IMREAD_GRAYSCALE);
  const CornerResult fid = cornerCheck(cv::max(shotF, shotNotF) > 128, want);
  const CornerResult con = cornerCheck(shotC > 100, want);
  std::cout << "track: fiducial corners within " << fid.corner_err << " px, lit at most " << fid.outside
            << " px outside; content corners within " << con.corner_err << " px, " << con.outside << " px outside"
            << std::endl;
  if (fid.corner_err > kCornerTol || fid.outside > kCornerTol) fail("track: the fiducial is not at the commanded corners");
  if (con.corner_err > kCornerTol || con.outside > kCornerTol) fail("track: the content is not at the commanded corners");
}

void caseTrack(const Args& a) {
  Harness h(a);
  runTrack(h);
}

void caseBadCommand(const Args& a) {
  Harness h(a);
  runTrack(h);
  projector_cmd_t bad = trackCommand(11, kQuad);
  bad.fiducial_corners[1][0] = 1100;  // outside the 1024 px wide projector image, still convex
  h.sendUntil(bad, [](const projector_state_t& s) { return s.cmd_seq == 11 && s.rejected >= 1; },
              "cmd_seq 11 rejected");
  std::cout << "bad_command: rejected: " << h.state().last_reject << std::endl;
  if (h.state().last_reject.find("outside the projector image") == std::string::npos)
    fail("bad_command: rejected for another reason than the corner outside the image");
  // The last good fiducial (F, ~F) with dark content slots, never anything else.
  rig::ShownState hidden = trackState(kQuad);
  hidden.content_hidden = true;
  const std::vector<std::pair<std::string, cv::Mat>> pics = {
      {"dark content", h.expected(rig::PatternKind::kContent, hidden)},
      {"F", h.expected(rig::PatternKind::kF, hidden)},
      {"notF", h.expected(rig::PatternKind::kNotF, hidden)}};
  h.awaitPicture({pics[0]}, "bad_command");  // the window's next refresh after the state was published
  h.classifyUntilSeen(pics, "bad_command", {"dark content", "F", "notF"}, 1.5);
}

void caseBlank(const Args& a) {
  Harness h(a);
  runTrack(h);
  projector_cmd_t blank{};
  blank.seq = 12;
  blank.mode = projector_cmd_t::MODE_BLANK;
  blank.request_id = -1;
  h.sendUntil(blank, [](const projector_state_t& s) { return s.cmd_seq == 12 && s.mode == projector_cmd_t::MODE_BLANK; },
              "BLANK in effect");
  rig::ShownState blank_state;  // kBlank
  h.awaitPicture({{"black", h.expected(rig::PatternKind::kBlack, blank_state)}}, "blank");
  const auto shots = h.shots(1.5);
  for (size_t i = 0; i < shots.size(); ++i) {
    double mx = 0;
    cv::minMaxLoc(shots[i], nullptr, &mx);
    if (mx != 0) {
      cv::imwrite((h.work() / "blank_unmatched.png").string(), shots[i]);
      fail("blank: screenshot " + std::to_string(i) + " is not black (max " + std::to_string(mx) + ")");
    }
  }
  std::cout << "blank: " << shots.size() << " screenshots, all black" << std::endl;
}

void caseInit(const Args& a) {
  Harness h(a);
  h.startXvfb();
  h.startProjector();
  rig::ShownState s;
  s.mode = rig::ProjectorMode::kInit;
  s.init_rect = kInitRect;
  const std::vector<std::pair<std::string, cv::Mat>> pics = {
      {"black", h.expected(rig::PatternKind::kBlack, s)},
      {"white", h.expected(rig::PatternKind::kWhite, s)},
      {"aruco", h.expected(rig::PatternKind::kAruco, s)},
      {"aruco_inv", h.expected(rig::PatternKind::kArucoInv, s)}};
  h.awaitPicture(pics, "init");
  h.classifyUntilSeen(pics, "init", {"black", "white", "aruco", "aruco_inv"});
  const cv::Mat m = cv::imread((h.work() / "init_aruco.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat mi = cv::imread((h.work() / "init_aruco_inv.png").string(), cv::IMREAD_GRAYSCALE);
  const CornerResult r = cornerCheck(cv::max(m, mi) > 128, display::toWindow(h.placement(), kInitRect));
  std::cout << "init: marker corners within " << r.corner_err << " px, " << r.outside << " px outside" << std::endl;
  if (r.corner_err > kCornerTol || r.outside > kCornerTol) fail("init: the marker is not at the init rectangle");
}

void caseAverage(const Args& a) {
  Harness h(a, "    show: average\n");
  h.startXvfb();
  h.startProjector();
  h.sendUntil(trackCommand(10, kQuad), [](const projector_state_t& s) { return s.cmd_seq == 10; }, "cmd_seq 10");
  const std::vector<std::pair<std::string, cv::Mat>> pics = {
      {"average", h.expected(rig::PatternKind::kContent, trackState(kQuad), true)}};
  h.awaitPicture(pics, "average");
  auto seen = h.classify(h.shots(1.0), pics, "average");
  if (!seen["average"]) fail("average: no screenshot");
}

/// Runs the projector to its end (at most 20 s); returns the exit code.
int runToExit(const Args& a, const fs::path& work, const std::vector<std::string>& extra, const std::string& display,
              std::string& log) {
  std::vector<std::string> argv = {a.projector, "--config", (work / "config.yaml").string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  test::Child c(argv, work / "exit.log", {"DISPLAY=" + display});
  const auto t0 = Clock::now();
  while (!c.exited() && secondsSince(t0) < 20) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (!c.exited()) fail("the projector did not exit within 20 s with " + (extra.empty() ? display : extra.back()));
  std::ifstream f(work / "exit.log");
  log.assign(std::istreambuf_iterator<char>(f), {});
  return WIFEXITED(c.status()) ? WEXITSTATUS(c.status()) : 128 + WTERMSIG(c.status());
}

void expectExit(const Args& a, Harness& h, const std::vector<std::string>& extra, const std::string& display,
                int want_code, const std::string& want_text) {
  std::string log;
  const int code = runToExit(a, h.work(), extra, display, log);
  std::cout << "bad_setup: exit " << code << ": " << log;
  if (code != want_code) fail("expected exit code " + std::to_string(want_code) + ", got " + std::to_string(code));
  if (log.find(want_text) == std::string::npos) fail("expected '" + want_text + "' in the output");
  for (const char* crash : {"terminate called", "Segmentation", "Aborted", "core dumped"})
    if (log.find(crash) != std::string::npos) fail(std::string("the projector crashed: ") + crash);
  int errors = 0;
  for (size_t p = log.find("[error]"); p != std::string::npos; p = log.find("[error]", p + 1)) ++errors;
  if (errors != 1) fail("expected one error line, got " + std::to_string(errors));
}

void caseBadSetup(const Args& a) {
  Harness h(a);
  // A display nobody serves (Xvfb's displays here are small numbers).
  expectExit(a, h, {}, ":7851", 1, "cannot open X display ':7851'");
  h.startXvfb();
  expectExit(a, h, {"--set", "projector.window.show=blink"}, h.display(), 2,
             "config.yaml: projector.window.show: expected sequence or average, got 'blink'");
  expectExit(a, h, {"--set", "projector.window.monitor=HDMI-9"}, h.display(), 1, "no monitor 'HDMI-9'");
  expectExit(a, h, {"--set", "projector.window.typo=1"}, h.display(), 2,
             "config.yaml: projector.window.typo: unknown key");
  expectExit(a, h, {"--set", "projector.content.image=/nonexistent.png"}, h.display(), 2,
             "config.yaml: projector.content.image: cannot read content image '/nonexistent.png'");
}

/// Fullscreen on a chosen monitor: a 2048 x 768 screen split into two RandR
/// monitors; monitor RIGHT gets the picture (scale 1), LEFT stays black.
void caseMonitor(const Args& a) {
  Harness h(a, "    monitor: RIGHT\n    show: average\n");
  h.startXvfb({2048, 768});
  h.xvfb().addMonitor("LEFT", {0, 0, 1024, 768});
  h.xvfb().addMonitor("RIGHT", {1024, 0, 1024, 768});
  h.startProjector();
  const std::string log = h.projectorLog();
  if (log.find("'RIGHT' 1024x768+1024+0, fullscreen") == std::string::npos)
    fail("monitor: the projector did not pick monitor RIGHT\n" + log);
  h.sendUntil(trackCommand(10, kQuad), [](const projector_state_t& s) { return s.cmd_seq == 10; }, "cmd_seq 10");
  // Expected: the 1024 x 768 picture at x = 1024, black on the left monitor.
  display::PictureRenderer r(kProjector, rig::makeTestCard({512, 512}));
  cv::Mat want(768, 2048, CV_8UC1, cv::Scalar(0));
  r.drawAverage(trackState(kQuad)).copyTo(want(cv::Rect(1024, 0, 1024, 768)));
  h.awaitPicture({{"right", want}}, "monitor");
  const auto seen = h.classify(h.shots(1.0), {{"right", want}}, "monitor");
  if (!seen.count("right")) fail("monitor: no screenshot");
}

/// The X server goes away under a running projector: one line, exit 1.
void caseDisplayLost(const Args& a) {
  Harness h(a);
  h.startXvfb();
  h.startProjector();
  h.stopXvfb();
  const auto t0 = Clock::now();
  while (!h.projector().exited() && secondsSince(t0) < 10) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (!h.projector().exited()) fail("display_lost: the projector still runs 10 s after its display went away");
  const int st = h.projector().status();
  const int code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  const std::string log = h.projectorLog();
  std::cout << "display_lost: exit " << code << " after " << secondsSince(t0) << " s" << std::endl;
  if (code != 1) fail("display_lost: expected exit 1, got " + std::to_string(code) + "\n" + log);
  if (log.find("lost the connection to the X display; exiting") == std::string::npos)
    fail("display_lost: no clear line in the log\n" + log);
  for (const char* crash : {"terminate called", "Segmentation", "Aborted", "core dumped", "XIO:"})
    if (log.find(crash) != std::string::npos) fail(std::string("display_lost: ") + crash + " in the log\n" + log);
}

void caseDemoLoop(const Args& a) {
  if (a.bin.empty() || a.source.empty()) fail("demo_loop needs --bin-dir and --source");
  Harness h(a);
  h.startXvfb();
  const fs::path out = h.work() / "run";
  fs::remove_all(out);
  // configs/sim.yaml with configs/window_demo.yaml over it, as documented,
  // and a third layer that relaxes the supervisor's liveness (10 s): under
  // ctest -j on this 2-vCPU machine a service can miss its 1 s heartbeat
  // while the machine is swamped, and this test is about the window backend
  // driving the loop, not about the supervisor.
  YAML::Node services = YAML::LoadFile(a.source + "/configs/sim.yaml")["services"];
  for (YAML::Node svc : services) {
    svc["liveness_timeout_s"] = 10.0;
    svc["startup_grace_s"] = 10.0;
  }
  const fs::path relaxed = h.work() / "relaxed_liveness.yaml";
  {
    YAML::Node top;
    top["services"] = services;
    YAML::Emitter e;
    e << top;
    std::ofstream(relaxed) << e.c_str() << "\n";
  }
  const std::string p = std::to_string(a.port), p1 = std::to_string(a.port + 1);
  test::Child sup({a.bin + "/stickies-supervisor", "--config", a.source + "/configs/sim.yaml", "--config",
                   a.source + "/configs/window_demo.yaml", "--config", relaxed.string(), "--set",
                   "run.out=" + out.string(), "--set", "run.duration_s=1", "--set", "rig.clock=lockstep", "--set",
                   "lcm.url=udpm://239.255.76.67:" + p + "?ttl=0&recv_buf_size=4194304", "--set",
                   "lcm.bulk_url=udpm://239.255.76.67:" + p1 + "?ttl=0&recv_buf_size=16777216", "--set",
                   "transport.ring=/stk_win_demo", "--set", "rig.camera_ring=/stk_win_demo_cam"},
                  h.work() / "supervisor.log", {"DISPLAY=" + h.display()});
  // The window (1024 x 768 at 0, 0) shows pictures while the loop runs.
  int lit_shots = 0, shots = 0;
  const auto t0 = Clock::now();
  while (!sup.exited() && secondsSince(t0) < 50) {
    const cv::Mat shot = h.screenshot();
    ++shots;
    if (cv::countNonZero(shot(cv::Rect(0, 0, 1024, 768)) > 0) > 1000) {
      if (!lit_shots) cv::imwrite((h.work() / "demo_loop.png").string(), shot);
      ++lit_shots;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (!sup.exited()) fail("demo_loop: the supervisor did not finish within 50 s");
  const int code = WIFEXITED(sup.status()) ? WEXITSTATUS(sup.status()) : -1;
  std::ifstream log(h.work() / "supervisor.log");
  const std::string text((std::istreambuf_iterator<char>(log)), {});
  if (code != 0) fail("demo_loop: supervisor exit " + std::to_string(code) + "\n" + text.substr(text.size() > 4000 ? text.size() - 4000 : 0));
  if (text.find("also sim (STICKIES_SIM_PROJECTOR)") == std::string::npos)
    fail("demo_loop: the projector did not run the window backend driving rig_sim");
  std::cout << "demo_loop: " << lit_shots << " of " << shots << " screenshots showed a picture in the window" << std::endl;
  if (lit_shots == 0) fail("demo_loop: the window never showed a picture");
  std::ifstream rf(out / "report.json");
  if (!rf) fail("demo_loop: no report.json in " + out.string());
  const nlohmann::json r = nlohmann::json::parse(rf);
  const double p50 = r["alignment_rms_px"]["p50"], p95 = r["alignment_rms_px"]["p95"];
  const int tracked = r["tracked_frames"], frames = r["frames"];
  std::cout << "demo_loop: " << frames << " frames, " << tracked << " tracked, alignment p50 " << p50 << " px, p95 "
            << p95 << " px" << std::endl;
  // loop.circular's bounds (the same loop with the sim backend).
  if (frames < 400 || tracked < 390 || p50 > 0.7 || p95 > 1.3) fail("demo_loop: the loop did not close as loop.circular does");
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  try {
    if (argc < 2) fail("usage: CASE --projector BIN --work DIR --port P");
    a.test = argv[1];
    for (int i = 2; i + 1 < argc; i += 2) {
      const std::string k = argv[i], v = argv[i + 1];
      if (k == "--projector") a.projector = v;
      else if (k == "--work") a.work = v;
      else if (k == "--port") a.port = std::stoi(v);
      else if (k == "--bin-dir") a.bin = v;
      else if (k == "--source") a.source = v;
      else fail("unknown argument " + k);
    }
    if (a.projector.empty() || a.work.empty()) fail("--projector and --work are required");
    if (a.test == "track") caseTrack(a);
    else if (a.test == "bad_command") caseBadCommand(a);
    else if (a.test == "blank") caseBlank(a);
    else if (a.test == "init") caseInit(a);
    else if (a.test == "average") caseAverage(a);
    else if (a.test == "bad_setup") caseBadSetup(a);
    else if (a.test == "demo_loop") caseDemoLoop(a);
    else if (a.test == "display_lost") caseDisplayLost(a);
    else if (a.test == "monitor") caseMonitor(a);
    else fail("unknown case " + a.test);
  } catch (const std::exception& e) {
    std::cerr << "window_projector_test: FAIL: " << e.what() << std::endl;
    return 1;
  }
  std::cout << "window_projector_test " << a.test << ": PASS" << std::endl;
  return 0;
}

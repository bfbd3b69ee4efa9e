// The window backend: the projector's picture on an ordinary display, for
// demos and for checking the geometry (docs/window-projector.md).
//
// apply() only records the command (a copy under a mutex: the service loop
// never waits for drawing). A refresh thread owns the X window and, at
// projector.window.fps, shows the picture of the latest state: in
// "sequence" the DMD's frame sequence slowed to the display (content, every
// n-th refresh F / ~F or an init frame; the fiducial flicker is visible at
// 60 Hz), in "average" what a person sees from a real DMD. Commands are
// coalesced: at 400 commands/s only the one in effect at a refresh is drawn.
// A picture that did not change is not sent again, and of one that did only
// the changed rectangle. The thread runs at projector.window.nice (10): on a
// small machine the loop's processes come first and the window may lag.
// OpenCV runs single-threaded here (its worker pool would compete with the
// loop for the same cores).
//
// drive_sim: the same accepted commands also go to stickies-rig-sim (the sim
// backend), so the simulated loop runs while the window shows its picture.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include <sys/resource.h>
#include <unistd.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "content/content_config.h"
#include "display/display_sequence.h"
#include "display/projector_picture.h"
#include "display/window_placement.h"
#include "projector_backend.h"
#include "rig/content.h"
#include "support/convert.h"
#include "support/service_main.h"
#include "window_config.h"
#include "window_x11.h"

namespace stickies::projector {
namespace {

using Clock = std::chrono::steady_clock;

class WindowProjector final : public ProjectorBackend {
 public:
  /// Opens the window on the refresh thread and waits up to kOpenWait for
  /// it: a failure within that time throws here (one clear line at start-up);
  /// a display that answers slowly (a loaded machine, a remote server) does
  /// not stall the service loop and its heartbeat, and a later failure is
  /// thrown from poll().
  /// `source`: a moving content (projector.content.source video, animation,
  /// audio_spectrum), shown in grey at the wall time since start; null: the
  /// still `content`.
  WindowProjector(const WindowConfig& cfg, cv::Mat content, std::unique_ptr<ProjectorBackend> sim,
                  std::unique_ptr<content::ContentSource> source = nullptr)
      : cfg_(cfg), picture_(cfg.projector, std::move(content)), sim_(std::move(sim)), source_(std::move(source)) {
    cv::setNumThreads(1);
    thread_ = std::thread([this] { run(); });
    std::unique_lock lock(mutex_);
    opened_cv_.wait_for(lock, kOpenWait, [this] { return open_ != Open::kPending; });
    if (open_ == Open::kFailed) {
      lock.unlock();
      thread_.join();
      throw std::runtime_error(open_error_);
    }
  }

  ~WindowProjector() override {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    const int64_t n = refreshes_.load();
    spdlog::info("projector: window: {} refreshes, {} pictures drawn ({:.2f} ms each on average), {} late", n, drawn_,
                 drawn_ ? draw_us_ / 1000.0 / static_cast<double>(drawn_) : 0.0, late_);
  }

  bool apply(const projector_cmd_t& cmd) override {
    if (sim_ && !sim_->apply(cmd)) return false;
    if (cmd.mode == projector_cmd_t::MODE_HOLD || cmd.mode == projector_cmd_t::MODE_TEST) return true;
    rig::ShownState s;
    switch (cmd.mode) {
      case projector_cmd_t::MODE_TRACK: s.mode = rig::ProjectorMode::kTrack; break;
      case projector_cmd_t::MODE_INIT: s.mode = rig::ProjectorMode::kInit; break;
      default: s.mode = rig::ProjectorMode::kBlank; break;
    }
    s.fiducial = support::toQuad(cmd.fiducial_corners);
    s.content_h = support::toMat3(cmd.content_h);
    s.content_hidden = cmd.content_hidden;
    s.init_rect = support::toQuad(cmd.init_rect);
    s.cmd_seq = cmd.seq;
    std::lock_guard lock(mutex_);
    // A repeated INIT (the start-up state is announced every 0.5 s) must not
    // restart the init cycle: only a change of mode does.
    s.mode_since = s.mode == pending_.mode ? pending_.mode_since : -1;
    pending_ = s;
    ++version_;
    return true;
  }

  int64_t binaryFrame() const override { return refreshes_.load(); }

  void poll() override {
    if (open_failed_.exchange(false)) {
      std::lock_guard lock(mutex_);
      throw std::runtime_error("projector.backend window: " + open_error_);
    }
    if (closed_.exchange(false)) {
      spdlog::warn("projector: window: the window was closed: stopping");
      support::requestStop();
    }
  }

  std::string describe() const override {
    std::string where;
    {
      std::lock_guard lock(mutex_);
      where = open_ == Open::kOk ? description_ : "opening the X display";
    }
    return "window (" + where + ", " + formatNumber(cfg_.fps) + " Hz, " +
           (cfg_.average ? std::string("average") : "sequence, fiducial every " + std::to_string(cfg_.fiducial_every)) +
           (sim_ ? ", also " + sim_->describe() : "") + ")";
  }

 private:
  enum class Open : uint8_t { kPending, kOk, kFailed };
  static constexpr auto kOpenWait = std::chrono::seconds(2);

  void run() {
    try {
      window_ = std::make_unique<X11Window>(cfg_.window);
      placement_ = display::fitPlacement(cfg_.projector, window_->size(), cfg_.max_scale);
      window_img_.create(window_->size(), CV_8UC1);
      window_img_.setTo(0);
      window_->show(window_img_);  // black until the first refresh
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      open_ = Open::kFailed;
      open_error_ = e.what();
      open_failed_ = true;
      opened_cv_.notify_all();
      return;
    }
    {
      std::lock_guard lock(mutex_);
      open_ = Open::kOk;
      description_ = window_->describe() + ", scale " + formatNumber(placement_.scale);
      opened_cv_.notify_all();
    }
    refreshLoop();
  }

  void refreshLoop() {
    if (cfg_.nice > 0 && setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), cfg_.nice) != 0)
      spdlog::warn("projector: window: could not set the refresh thread's nice value to {}", cfg_.nice);
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / cfg_.fps));
    auto next = Clock::now();
    uint64_t shown_version = ~0ull;
    rig::PatternKind shown_kind = rig::PatternKind::kBlack;
    rig::ShownState state;
    const auto start = Clock::now();
    for (int64_t n = 0; !stop_; ++n) {
      uint64_t version;
      {
        std::lock_guard lock(mutex_);
        if (pending_.mode_since < 0) pending_.mode_since = display::fiducialSlotOf(n, cfg_.fiducial_every);
        state = pending_;
        version = version_;
      }
      const rig::PatternKind kind =
          cfg_.average ? rig::PatternKind::kContent : display::sequencePattern(state, n, cfg_.fiducial_every);
      bool content_moved = false;
      if (source_ && state.mode == rig::ProjectorMode::kTrack && !state.content_hidden && (cfg_.average || kind == rig::PatternKind::kContent)) {
        cv::cvtColor(source_->frameAt(std::chrono::duration<double>(Clock::now() - start).count()), grey_,
                     cv::COLOR_BGR2GRAY);
        picture_.setContent(grey_);
        content_moved = true;
      }
      if (version != shown_version || kind != shown_kind || content_moved) {
        const auto t0 = Clock::now();
        const cv::Mat& img = cfg_.average ? picture_.drawAverage(state) : picture_.draw(kind, state);
        display::placeInto(img, placement_, window_->size(), window_img_);
        window_->show(window_img_);
        draw_us_ += std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
        ++drawn_;
        shown_version = version;
        shown_kind = kind;
      }
      if (!window_->pumpEvents()) closed_ = true;
      refreshes_ = n + 1;
      next += period;
      const auto now = Clock::now();
      if (now > next + period) {  // fell behind (a loaded machine): skip, do not race to catch up
        ++late_;
        next = now;
      }
      std::this_thread::sleep_until(next);
    }
  }

  WindowConfig cfg_;
  // The refresh thread's own: the window, the pictures, where they go.
  std::unique_ptr<X11Window> window_;
  display::PictureRenderer picture_;
  display::Placement placement_;
  cv::Mat window_img_;
  std::unique_ptr<ProjectorBackend> sim_;
  std::unique_ptr<content::ContentSource> source_;
  cv::Mat grey_;

  mutable std::mutex mutex_;  // guards what follows
  rig::ShownState pending_;   // the state in effect (mode_since -1: set at the next refresh)
  uint64_t version_ = 0;
  Open open_ = Open::kPending;
  std::string open_error_, description_;
  std::condition_variable opened_cv_;
  std::atomic<bool> open_failed_{false};

  std::thread thread_;
  std::atomic<bool> stop_{false}, closed_{false};
  std::atomic<int64_t> refreshes_{0};
  double draw_us_ = 0;  // refresh thread; read after join
  int64_t drawn_ = 0, late_ = 0;
};

}  // namespace

std::unique_ptr<ProjectorBackend> makeWindowProjector(const Config& p, support::LcmEndpoint& lcm, const Channels& ch) {
  const WindowConfig cfg = parseWindowConfig(p);
  cv::Mat content;
  // A missing file is said in one line (imread would add an OpenCV warning).
  if (!cfg.content_image.empty() && !std::filesystem::is_regular_file(cfg.content_image))
    throw ConfigError(p.sectionOr("content").where("image") + ": cannot read content image '" + cfg.content_image +
                      "' (no such file)");
  try {
    content = rig::loadContent(cfg.content_image, cfg.content_size);
  } catch (const std::runtime_error& e) {
    throw ConfigError(p.sectionOr("content").where("image") + ": " + e.what());
  }
  // Moving content (common/content); the still image above stays the path for source: image.
  const Config content_cfg = p.sectionOr("content");
  const content::ContentSpec spec = content::parseContentSpec(content_cfg);
  std::unique_ptr<content::ContentSource> source;
  if (spec.source != "image") source = content::openContent(spec, content_cfg);
  std::unique_ptr<ProjectorBackend> sim = cfg.drive_sim ? makeSimProjector(p, lcm, ch) : nullptr;
  try {
    return std::make_unique<WindowProjector>(cfg, std::move(content), std::move(sim), std::move(source));
  } catch (const ConfigError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("projector.backend window: ") + e.what());
  }
}

}  // namespace stickies::projector

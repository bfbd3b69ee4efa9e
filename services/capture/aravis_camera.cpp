#include "aravis_camera.h"
#include "aravis_frame_check.h"

#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <random>

#include <arv.h>
#include <spdlog/spdlog.h>

#include "support/clock.h"

namespace stickies::capture {
namespace {

constexpr int64_t kPopSliceUs = 2000;  // LCM waits at most this long behind a stream pop

const char* statusName(ArvBufferStatus s) {
  switch (s) {
    case ARV_BUFFER_STATUS_SUCCESS: return "success";
    case ARV_BUFFER_STATUS_CLEARED: return "cleared";
    case ARV_BUFFER_STATUS_TIMEOUT: return "timeout";
    case ARV_BUFFER_STATUS_MISSING_PACKETS: return "missing packets";
    case ARV_BUFFER_STATUS_WRONG_PACKET_ID: return "wrong packet id";
    case ARV_BUFFER_STATUS_SIZE_MISMATCH: return "size mismatch";
    case ARV_BUFFER_STATUS_FILLING: return "filling";
    case ARV_BUFFER_STATUS_ABORTED: return "aborted";
    default: return "failed";
  }
}

std::string hex(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

}  // namespace

AravisCamera::AravisCamera(const AravisConfig& cfg, support::LcmEndpoint& lcm, const Channels& ch)
    : cfg_(cfg), lcm_(lcm), mapper_(makePatternMapper(cfg, lcm, ch)), status_(lcm, ch.heartbeat, "capture.camera") {
  last_frame_us_ = support::monoUs();
  thread_ = std::thread([this] { worker(); });
}

AravisCamera::~AravisCamera() {
  if (session_) dropPending();
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
    if (session_ && starved_) session_->markDead();  // no frames lately: do not wait on it
    if (session_) retired_.push_back(std::move(session_));
    if (ready_) retired_.push_back(std::move(ready_));
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  const AravisCounters c = counters();
  spdlog::info("capture: aravis: {} frames delivered; incomplete {}, timed out {}, other failed {}, wrong format {}, "
               "unmatched {}, id gaps {}; {} opens, {} failed, {} disconnects",
               c.delivered, c.incomplete, c.timeouts, c.other_failed, c.wrong_format, c.unmatched, c.id_gaps, c.opens,
               c.open_failures, c.disconnects);
  if (latency_.frames() > 0)
    spdlog::info("capture: aravis: where a frame's time went ({} frames): {}", latency_.frames(), latency_.summary());
  if (cfg_.pattern_source != PatternSource::kSim)
    spdlog::info("capture: aravis: {} frames with an unknown pattern (no reported projector state covers them), {} "
                 "projector states refused", c.unknown_pattern, mapper_->badStates());
  if (cfg_.pattern_source != PatternSource::kSim && cfg_.predict)
    spdlog::info("capture: aravis: {} frames published from a predicted shown state: {} confirmed by the device's "
                 "report, {} contradicted, {} not checkable, {} not checked yet", c.predicted, c.prediction_confirmed,
                 c.prediction_contradicted, c.prediction_unconfirmable,
                 c.predicted - c.prediction_confirmed - c.prediction_contradicted - c.prediction_unconfirmable);
  if (const std::string waits = mapper_->predictionWaits(); !waits.empty())
    spdlog::info("capture: aravis: frames that waited for the device's report instead: {}", waits);
}

std::string AravisCamera::describe() const {
  return std::string("aravis (") + (cfg_.device.empty() ? "first camera found" : cfg_.device) + ", trigger " +
         toString(cfg_.trigger) + (cfg_.trigger == TriggerMode::kHardware ? " " + cfg_.trigger_source : "") +
         ", pattern from " + toString(cfg_.pattern_source) + ")";
}

AravisCounters AravisCamera::counters() const {
  std::lock_guard<std::mutex> lk(mu_);
  AravisCounters c = counters_;
  c.unknown_pattern = mapper_->unknown();  // the mapper runs on the spin() thread, as its callers
  const PatternMapper::Predictions p = mapper_->predictions();
  c.predicted = p.published;
  c.prediction_confirmed = p.confirmed;
  c.prediction_contradicted = p.contradicted;
  c.prediction_unconfirmable = p.unconfirmable;
  return c;
}

uint64_t AravisCamera::dropped() const {
  const AravisCounters c = counters();
  return c.incomplete + c.timeouts + c.other_failed + c.wrong_format + c.unmatched + c.id_gaps;
}

std::string AravisCamera::lastError() const {
  std::lock_guard<std::mutex> lk(mu_);
  return last_error_;
}

// ---- connection thread ----------------------------------------------------

void AravisCamera::worker() {
  std::mt19937 rng(std::random_device{}());
  std::uniform_real_distribution<double> jitter(0.8, 1.2);
  double backoff_s = cfg_.reconnect_initial_s;
  std::string logged;  // the last failure logged: a repeat is not logged again
  const auto trigger_period =
      cfg_.trigger == TriggerMode::kSoftware && cfg_.software_trigger_hz > 0 ? std::chrono::nanoseconds(static_cast<int64_t>(1e9 / cfg_.software_trigger_hz))
                                   : std::chrono::nanoseconds(0);
  auto next_trigger = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lk(mu_);
  for (;;) {
    while (!retired_.empty()) {  // closing may block on a dead camera: not under the lock
      std::shared_ptr<AravisSession> s = std::move(retired_.back());
      retired_.pop_back();
      lk.unlock();
      const int64_t t0 = support::monoUs();
      s.reset();
      if (support::monoUs() - t0 > 200000)
        spdlog::info("capture: aravis: closing the camera took {:.1f} s", (support::monoUs() - t0) / 1e6);
      lk.lock();
    }
    if (stop_) break;
    if (need_open_ && !ready_) {
      lk.unlock();
      std::shared_ptr<AravisSession> s;
      std::string error;
      try {
        s = AravisSession::open(cfg_);
      } catch (const AravisError& e) {
        error = e.what();
      } catch (const std::exception& e) {
        error = std::string("unexpected: ") + e.what();
      }
      lk.lock();
      if (s) {
        spdlog::info("capture: aravis: streaming from {}: {}x{} Mono8, exposure {} us, gain {}, trigger {}{}",
                     s->describe(), s->width(), s->height(), formatNumber(s->exposureUs()), formatNumber(s->gain()),
                     toString(cfg_.trigger),
                     cfg_.trigger == TriggerMode::kHardware ? " on " + cfg_.trigger_source : std::string());
        ++counters_.opens;
        need_open_ = false;
        backoff_s = cfg_.reconnect_initial_s;
        logged.clear();
        trigger_ = s;
        ready_ = std::move(s);
        next_trigger = std::chrono::steady_clock::now();
        continue;
      }
      ++counters_.open_failures;
      last_error_ = error;
      if (error != logged)
        spdlog::error("capture: aravis: {} (retrying with backoff up to {} s)", error,
                      formatNumber(cfg_.reconnect_max_s));
      logged = error;
      const double wait_s = backoff_s * jitter(rng);
      backoff_s = std::min(backoff_s * 2.0, cfg_.reconnect_max_s);
      cv_.wait_for(lk, std::chrono::duration<double>(wait_s), [&] { return stop_ || !retired_.empty(); });
      continue;
    }
    if (probe_) {
      std::shared_ptr<AravisSession> s = std::move(probe_);
      lk.unlock();
      std::string why;
      const bool ok = s->probe(&why);
      s.reset();  // not the last owner: spin() or the retired list closes it
      lk.lock();
      if (!ok) probe_failure_ = why.empty() ? "no answer" : why;
      continue;
    }
    if (trigger_period.count() > 0 && !trigger_.expired()) {
      if (std::chrono::steady_clock::now() >= next_trigger) {
        std::shared_ptr<AravisSession> s = trigger_.lock();
        lk.unlock();
        std::string why;
        if (s && !s->softwareTrigger(&why)) spdlog::warn("capture: aravis: TriggerSoftware failed: {}", why);
        s.reset();
        lk.lock();
        next_trigger += trigger_period;
        const auto now = std::chrono::steady_clock::now();
        if (next_trigger < now - trigger_period * 4) next_trigger = now;  // fell behind: do not burst
        continue;
      }
      cv_.wait_until(lk, next_trigger, [&] { return stop_ || !retired_.empty() || probe_ || (need_open_ && !ready_); });
      continue;
    }
    cv_.wait(lk, [&] { return stop_ || !retired_.empty() || probe_ || (need_open_ && !ready_) ||
                              (trigger_period.count() > 0 && !trigger_.expired()); });
  }
}

// ---- spin()'s thread --------------------------------------------------------

void AravisCamera::adopt() {
  std::lock_guard<std::mutex> lk(mu_);
  if (session_ || !ready_) return;
  session_ = std::move(ready_);
  have_id_ = false;
  have_offset_ = false;
  format_reported_ = false;
  starved_ = false;
  last_frame_us_ = support::monoUs();
}

void AravisCamera::drainLcm() { lcm_.drain(); }

void AravisCamera::waitLcm(int64_t us) { lcm_.wait(us); }

int8_t AravisCamera::state() const {
  std::lock_guard<std::mutex> lk(mu_);
  if (counters_.opens == 0) return counters_.open_failures ? heartbeat_t::DEGRADED : heartbeat_t::STARTING;
  return (session_ && !starved_) ? heartbeat_t::RUNNING : heartbeat_t::DEGRADED;
}

void AravisCamera::spin(int timeout_ms) {
  const int64_t end = support::monoUs() + static_cast<int64_t>(timeout_ms) * 1000;
  for (;;) {
    adopt();
    drainLcm();
    const int64_t left = end - support::monoUs();
    if (!session_) {
      if (left > 0) waitLcm(std::min<int64_t>(left, 10000));
    } else if (pending_.buffer) {
      // A frame waits for the report of what was shown: LCM only, no new
      // buffer before it (frames go out in order), and spin() returns on
      // time so that the service keeps its heartbeat meanwhile.
      if (!retryPending() && left > 0) waitLcm(std::min<int64_t>(left, 1000));
    } else {
      ArvBuffer* b = session_->pop(std::clamp<int64_t>(left, 0, kPopSliceUs));
      if (b && onBuffer(b)) session_->push(b);
      if (session_) checkHealth();
    }
    if (support::monoUs() >= end) break;
  }
  uint64_t delivered;
  {
    std::lock_guard<std::mutex> lk(mu_);
    delivered = counters_.delivered;
  }
  status_.tick(static_cast<int64_t>(delivered), seq_, state());
}

bool AravisCamera::onBuffer(ArvBuffer* b) {
  FrameStamps stamps;
  stamps.popped_utime = stampUtime();
  stamps.done_utime = AravisSession::takeDoneUtime(b);
  const ArvBufferStatus st = arv_buffer_get_status(b);
  if (st != ARV_BUFFER_STATUS_SUCCESS) {
    uint64_t n;
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (st == ARV_BUFFER_STATUS_MISSING_PACKETS) ++counters_.incomplete;
      else if (st == ARV_BUFFER_STATUS_TIMEOUT) ++counters_.timeouts;
      else ++counters_.other_failed;
      n = counters_.incomplete + counters_.timeouts + counters_.other_failed;
    }
    if (failed_logged_++ < 10 || n % 1000 == 0)
      spdlog::warn("capture: aravis: frame {} dropped: buffer {} ({} failed buffers so far)", arv_buffer_get_frame_id(b),
                   statusName(st), n);
    return true;
  }
  last_frame_us_ = support::monoUs();
  starved_ = false;
  const ArvPixelFormat pf = arv_buffer_get_image_pixel_format(b);
  const int w = arv_buffer_get_image_width(b), h = arv_buffer_get_image_height(b);
  size_t size = 0;
  const uint8_t* px = static_cast<const uint8_t*>(arv_buffer_get_image_data(b, &size));
  int pad_x = 0, pad_y = 0;
  arv_buffer_get_image_padding(b, &pad_x, &pad_y);
  const BufferCheck check = checkMono8Buffer(BufferFacts{static_cast<uint32_t>(pf), w, h, pad_x, pad_y, px != nullptr, size},
                                             ARV_PIXEL_FORMAT_MONO_8, session_->width(), session_->height());
  const int stride = check.stride;
  if (!check.ok) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      ++counters_.wrong_format;
      last_error_ = "the camera streams pixel format " + hex(pf) + " " + std::to_string(w) + "x" + std::to_string(h) +
                    ", the loop needs Mono8 " + std::to_string(session_->width()) + "x" +
                    std::to_string(session_->height());
    }
    if (!format_reported_) {
      spdlog::error("capture: aravis: {} (a feature override in capture.aravis.features?): frames dropped",
                    lastError());
      format_reported_ = true;
    }
    return true;
  }

  FrameFacts f;
  f.frame_id = arv_buffer_get_frame_id(b);
  // Frame ids: GigE Vision 1.x counts 1..65535 and wraps (0 is invalid);
  // USB3 Vision and GigE Vision 2 extended ids are 64 bit.
  uint64_t step = 1;
  if (have_id_) {
    if (session_->isGigE() && f.frame_id <= 0xffff && last_id_ <= 0xffff)
      step = f.frame_id > last_id_ ? f.frame_id - last_id_ : f.frame_id + 65535 - last_id_;
    else
      step = f.frame_id > last_id_ ? f.frame_id - last_id_ : 1;
    if (step > 1 && cfg_.pattern_source != PatternSource::kSim) {
      std::lock_guard<std::mutex> lk(mu_);
      counters_.id_gaps += step - 1;
    }
  }
  have_id_ = true;
  last_id_ = f.frame_id;
  f.seq = seq_ + static_cast<int64_t>(step);  // a new session goes on from the last one's seq
  // Host time of the device time stamp: the offset is the smallest
  // (system - device) difference seen in this session, i.e. without the
  // transfer delay of the frame at hand.
  const int64_t dev_ns = static_cast<int64_t>(arv_buffer_get_timestamp(b));
  const int64_t sys_ns = static_cast<int64_t>(arv_buffer_get_system_timestamp(b));
  if (dev_ns != 0 && sys_ns != 0) {
    if (!have_offset_ || sys_ns - dev_ns < offset_ns_) offset_ns_ = sys_ns - dev_ns;
    have_offset_ = true;
    f.exposure_utime = (dev_ns + offset_ns_) / 1000;
  } else {
    f.exposure_utime = sys_ns ? sys_ns / 1000 : support::nowUtime();
  }
  stamps.first_utime = sys_ns / 1000;
  // The stream thread stamps a buffer just after queueing it, so spin() can
  // pop it first and a stamp can be left from the buffer's previous frame:
  // only a time between this frame's first packet and its pop is its own.
  if (stamps.done_utime < stamps.first_utime || stamps.done_utime > stamps.popped_utime) stamps.done_utime = 0;
  // A device clock within 10 s of ours is ours (the sim bridge's camera, a
  // PTP-synchronised one): its stamp then says when the exposure was.
  if (dev_ns != 0 && std::abs(sys_ns - dev_ns) < 10'000'000'000LL) stamps.device_utime = dev_ns / 1000;
  if (cfg_.pattern_source == PatternSource::kLineStatus && session_->chunkParser() && arv_buffer_has_chunks(b)) {
    GError* err = nullptr;
    const gint64 v = arv_chunk_parser_get_integer_value(session_->chunkParser(), b, cfg_.line_chunk.c_str(), &err);
    if (!err) f.lines = v;
    g_clear_error(&err);
  }

  meta_.seq = f.seq;
  meta_.exposure_utime = f.exposure_utime;
  meta_.sim_time_us = -1;
  meta_.exposure_us = static_cast<float>(session_->exposureUs());
  meta_.gain = 1.0f;  // the configured operating point
  // Every projector state already here first: a prediction relies on
  // knowing each of the projector's own commands published before the
  // exposure (device/shown_prediction.h).
  if (cfg_.predict) drainLcm();
  bool retry = false;
  const bool ok = mapper_->map(f, meta_, &retry);
  seq_ = f.seq;
  Pending p{b, f, px, w, h, stride, 0, stamps};
  if (!ok && retry && mapper_->waitMs() > 0) {
    // The report of what was shown (rig_sim's metadata, the projector's
    // state) and the frame race each other: the frame waits for it, and
    // spin() goes on handling LCM (retryPending).
    p.until_us = support::monoUs() + static_cast<int64_t>(mapper_->waitMs()) * 1000;
    pending_ = p;
    return false;
  }
  finish(p, ok || (retry && mapper_->giveUp(f, meta_)));
  return true;
}

bool AravisCamera::retryPending() {
  Pending& p = pending_;
  bool retry = false;
  bool ok = mapper_->retryMap(p.facts, meta_, &retry);
  if (!ok && retry && support::monoUs() < p.until_us) return false;
  if (!ok && retry) ok = mapper_->giveUp(p.facts, meta_);
  finish(p, ok);
  ArvBuffer* b = p.buffer;
  pending_ = Pending{};
  session_->push(b);
  return true;
}

void AravisCamera::finish(const Pending& p, bool mapped) {
  FrameStamps stamps = p.stamps;
  stamps.mapped_utime = stampUtime();
  if (!mapped) {
    std::lock_guard<std::mutex> lk(mu_);
    if (counters_.unmatched++ % 100 == 0)
      spdlog::warn("capture: aravis: frame id {} matches no {} metadata ({} so far): dropped", p.facts.frame_id,
                   toString(cfg_.pattern_source), counters_.unmatched);
    return;
  }
  meta_.width = static_cast<int16_t>(p.width);
  meta_.height = static_cast<int16_t>(p.height);
  CapturedFrame out;
  out.meta = &meta_;
  out.pixels = p.pixels;
  out.width = p.width;
  out.height = p.height;
  out.stride = p.stride;
  if (sink_) sink_(out);
  stamps.published_utime = stampUtime();
  latency_.record(stamps);
  std::lock_guard<std::mutex> lk(mu_);
  ++counters_.delivered;
}

void AravisCamera::dropPending() {
  if (!pending_.buffer) return;
  finish(pending_, false);  // its session goes: counted as unmatched
  session_->push(pending_.buffer);
  pending_ = Pending{};
}

void AravisCamera::checkHealth() {
  std::string lost;
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (!probe_failure_.empty()) {
      lost = "the camera does not answer (" + probe_failure_ + ")";
      probe_failure_.clear();
    }
  }
  if (lost.empty() && session_->controlLost()) lost = "the camera's control channel was lost (heartbeat failed)";
  if (!lost.empty()) return disconnect(lost);
  const int64_t quiet_us = support::monoUs() - last_frame_us_;
  if (quiet_us < static_cast<int64_t>(cfg_.frame_timeout_ms) * 1000) return;
  // No frame for a while: a trigger line that is not driven, or a camera
  // that is gone. Log once per silence, ask the connection thread to probe.
  last_frame_us_ = support::monoUs();
  {
    std::lock_guard<std::mutex> lk(mu_);
    ++counters_.frame_timeouts;
    if (!probe_) probe_ = session_;
    if (!starved_) {
      last_error_ = "no frame for " + std::to_string(cfg_.frame_timeout_ms) + " ms (trigger " + toString(cfg_.trigger) +
                    (cfg_.trigger == TriggerMode::kHardware ? " on " + cfg_.trigger_source + ": is it driven?)" : ")");
      spdlog::warn("capture: aravis: {}", last_error_);
    }
  }
  starved_ = true;
  cv_.notify_all();
}

void AravisCamera::disconnect(const std::string& why) {
  spdlog::error("capture: aravis: camera lost: {}; reconnecting", why);
  dropPending();
  {
    std::lock_guard<std::mutex> lk(mu_);
    ++counters_.disconnects;
    last_error_ = why;
    session_->markDead();
    retired_.push_back(std::move(session_));
    if (probe_) probe_.reset();
    need_open_ = true;
  }
  session_.reset();
  cv_.notify_all();
}

std::unique_ptr<CameraBackend> makeAravisCamera(const Config& c, support::LcmEndpoint& lcm, const Channels& ch) {
  return std::make_unique<AravisCamera>(parseAravisConfig(c), lcm, ch);
}

}  // namespace stickies::capture

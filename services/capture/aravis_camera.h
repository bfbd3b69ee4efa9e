#pragma once
// The aravis backend: a GigE Vision / USB3 Vision camera through Aravis.
//
// A connection thread opens and configures the camera (AravisSession) and
// reopens it after a failure with a capped exponential backoff; everything
// that may block on the camera's control channel (open, probe, close,
// software triggers) runs there. spin() only pops stream buffers with a
// timeout and dispatches LCM, so the service keeps its heartbeat with no
// camera at all. Each failure is one clear log line; the camera's state is
// published as the heartbeat of "capture.camera" (RUNNING while frames
// arrive, DEGRADED while disconnected, reconnecting or starved of frames,
// STARTING before the first open), progress = frames delivered.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "aravis_config.h"
#include "aravis_latency.h"
#include "aravis_pattern.h"
#include "aravis_session.h"
#include "camera_backend.h"

namespace stickies::capture {

/// Counters since the backend started (all sessions).
struct AravisCounters {
  uint64_t delivered = 0;      ///< frames given to the sink
  uint64_t incomplete = 0;     ///< buffers with missing packets (status MISSING_PACKETS)
  uint64_t timeouts = 0;       ///< buffers given up by the stream (status TIMEOUT)
  uint64_t other_failed = 0;   ///< other failed buffer statuses (aborted, size mismatch, ...)
  uint64_t wrong_format = 0;   ///< complete buffers that were not Mono8 or not the configured size
  uint64_t unmatched = 0;      ///< frames no pattern could be attributed to (sim: no rig metadata)
  uint64_t unknown_pattern = 0;  ///< projector_state: frames published as PATTERN_UNKNOWN (no reported state covers them)
  uint64_t predicted = 0;       ///< projector_state predict: frames published from a predicted shown state
  uint64_t prediction_confirmed = 0;     ///< of those, confirmed by the device's later report
  uint64_t prediction_contradicted = 0;  ///< contradicted by it (each starts the fallback to waiting for reports)
  uint64_t prediction_unconfirmable = 0; ///< not checkable (the device's reports of that slot were lost)
  uint64_t id_gaps = 0;        ///< frames missing from the frame-id sequence (never arrived)
  uint64_t frame_timeouts = 0; ///< periods of frame_timeout_ms without a frame while streaming
  uint64_t opens = 0;          ///< successful opens
  uint64_t open_failures = 0;  ///< failed opens
  uint64_t disconnects = 0;    ///< sessions ended by a lost camera
};

class AravisCamera final : public CameraBackend {
 public:
  AravisCamera(const AravisConfig& cfg, support::LcmEndpoint& lcm, const Channels& ch);
  ~AravisCamera() override;

  void start(Sink sink) override { sink_ = std::move(sink); }
  void spin(int timeout_ms) override;
  bool stillValid() override { return true; }  // the buffer is ours until spin() pushes it back
  std::string describe() const override;
  uint64_t dropped() const override;

  AravisCounters counters() const;
  bool streaming() const { return static_cast<bool>(session_); }
  /// The last failure, one line ("" when none yet).
  std::string lastError() const;
  /// Per-stage times of the frames delivered (read on spin()'s thread).
  const LatencyStages& latency() const { return latency_; }

 private:
  void worker();
  void adopt();
  void drainLcm();
  void waitLcm(int64_t us);
  /// A frame to the sink; false when it waits for a report (pending_: the buffer is kept).
  bool onBuffer(ArvBuffer* b);
  struct Pending {
    ArvBuffer* buffer = nullptr;  ///< kept from the stream until the frame is finished
    FrameFacts facts;
    const uint8_t* pixels = nullptr;
    int width = 0, height = 0, stride = 0;
    int64_t until_us = 0;         ///< monotonic: give up waiting for the report then
    FrameStamps stamps;
  };
  /// Maps the waiting frame again; true when it is finished (delivered or dropped, buffer pushed back).
  bool retryPending();
  void finish(const Pending& p, bool mapped);
  void dropPending();
  void checkHealth();
  void disconnect(const std::string& why);
  int8_t state() const;

  AravisConfig cfg_;
  support::LcmEndpoint& lcm_;
  std::unique_ptr<PatternMapper> mapper_;
  support::Heartbeat status_;
  Sink sink_;

  // Shared with the connection thread (mu_).
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  bool need_open_ = true;
  std::shared_ptr<AravisSession> ready_;                 // opened, not yet adopted by spin()
  std::vector<std::shared_ptr<AravisSession>> retired_;  // to close on the connection thread
  std::shared_ptr<AravisSession> probe_;                 // to probe on the connection thread
  std::weak_ptr<AravisSession> trigger_;                 // software_trigger_hz target
  std::string probe_failure_;
  std::string last_error_;
  AravisCounters counters_;
  std::thread thread_;

  // spin()'s thread only.
  std::shared_ptr<AravisSession> session_;
  frame_t meta_{};
  bool have_id_ = false;
  uint64_t last_id_ = 0;
  int64_t seq_ = -1;  // the last frame's seq
  int64_t offset_ns_ = 0;
  bool have_offset_ = false;
  int64_t last_frame_us_ = 0;
  bool starved_ = false;
  bool format_reported_ = false;
  uint64_t failed_logged_ = 0;
  int8_t last_pattern_ = -1;
  Pending pending_;
  LatencyStages latency_;
};

}  // namespace stickies::capture

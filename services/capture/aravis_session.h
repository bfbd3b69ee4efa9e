#pragma once
// One open camera streaming through Aravis: opened, configured (Mono8,
// region, binning, exposure, gain, trigger, feature overrides, GigE stream
// options) and acquiring, with its stream buffers preallocated. Destroying
// it stops the acquisition and releases the camera.
//
// Threading: open(), probe() and the destructor talk to the device over its
// control channel and may block for seconds when the camera is gone: the
// backend calls them from its connection thread, never from spin(). pop()
// and push() only touch the stream's queues and never block longer than
// their timeout.
#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "aravis_config.h"

// Aravis' C types, so that this header needs no <arv.h>.
typedef struct _ArvCamera ArvCamera;
typedef struct _ArvStream ArvStream;
typedef struct _ArvBuffer ArvBuffer;
typedef struct _ArvChunkParser ArvChunkParser;

namespace stickies::capture {

/// A failure to open or configure the camera: one line that says what and why.
class AravisError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class AravisSession {
 public:
  /// Opens and starts streaming; AravisError with a one-line reason.
  static std::unique_ptr<AravisSession> open(const AravisConfig& cfg);
  ~AravisSession();
  AravisSession(const AravisSession&) = delete;
  AravisSession& operator=(const AravisSession&) = delete;

  /// The next filled (or failed) buffer, or nullptr after `timeout_us`.
  ArvBuffer* pop(int64_t timeout_us);
  /// Gives a popped buffer back to the stream.
  void push(ArvBuffer* b);
  /// When Aravis' stream thread completed popped buffer `b` (its last
  /// packet), host clock us; 0 when not known (yet).
  static int64_t takeDoneUtime(ArvBuffer* b);
  /// The device's control channel was lost (GigE heartbeat failed, USB unplugged).
  bool controlLost() const { return control_lost_.load(); }
  /// Reads a register: false when the device does not answer (blocks up to
  /// the control channel's retries, ~1-3 s).
  bool probe(std::string* why = nullptr);
  /// TriggerSoftware once; false (and `why`) when the device refused.
  bool softwareTrigger(std::string* why = nullptr);
  /// GigE only: packets resent and missing since the stream started.
  void gvPacketStats(uint64_t* resent, uint64_t* missing) const;
  /// The camera is gone: closing skips AcquisitionStop (each control
  /// request to a dead camera waits for all its retries).
  void markDead() { dead_.store(true); }
  /// Chunk parser for line_status (nullptr when the camera has no chunks).
  ArvChunkParser* chunkParser() const { return chunk_parser_; }

  const std::string& describe() const { return description_; }
  bool isGigE() const { return gige_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double exposureUs() const { return exposure_us_; }
  double gain() const { return gain_; }

 private:
  AravisSession() = default;
  static void onControlLost(void* device, void* self);

  ArvCamera* camera_ = nullptr;
  ArvStream* stream_ = nullptr;
  ArvChunkParser* chunk_parser_ = nullptr;
  unsigned long control_lost_handler_ = 0;
  std::atomic<bool> control_lost_{false};
  std::atomic<bool> dead_{false};
  std::vector<std::unique_ptr<std::atomic<int64_t>>> done_utime_;  ///< per buffer: stream thread -> spin()
  bool acquiring_ = false;
  bool gige_ = false;
  int width_ = 0, height_ = 0;
  double exposure_us_ = 0, gain_ = 0;
  std::string description_;
};

}  // namespace stickies::capture

#pragma once
// A synthetic run of the closed loop, as the LCM events an lcm-logger would
// have recorded, with the values every report field must come out with.
//
// 400 frames at 400 Hz: 20 initialisation frames (WHITE, BLACK, ARUCO,
// ARUCO_INV; templates at seq 15 and 19), then F/~F. Alignment error
// 0.5..1.0 px (pattern of 5) except a 3 px stretch at seq 200..219; as
// shown (over the command's display interval) 0.25 px more. Frames
// 100 and 101 have no surface/fiducial/command (dropped), 150 is
// FRAME_DROPPED with a HOLD command, 300..304 are LOST (fiducial FAILED,
// HOLD). Three malformed messages (a wrong fingerprint on the surface
// channel, a truncated fiducial, a truth_t with NaN) and one message on a
// channel nobody knows.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace stickies::synth {

struct Event {
  std::string channel;
  int64_t utime = 0;
  std::vector<uint8_t> bytes;
  bool bulk = false;  // observer / frame record: the bulk URL's log
};

struct Spec {
  int frames = 400;
  int init_frames = 20;
  int image_width = 320, image_height = 240;
  std::string truth_channel = "STICKIES_TRUTH";  // renamed through run_t.config_yaml when different
};

/// What the generator built, per tracking-phase frame (NaN / absent when not
/// defined), for the test to compute the expected report from.
struct Truth {
  std::map<std::string, int64_t> count, malformed;  // per channel
  std::vector<double> alignment, visual, surface_err, fiducial_err;  // tracking phase
  std::vector<double> shown;  // alignment_shown_px per tracking frame (NaN: its command's interval not reported)
  std::map<std::string, std::vector<double>> stage_ms;               // latency_ms keys
};

std::vector<Event> makeEvents(const Spec& spec, Truth* truth);
/// Writes the events (sorted by utime) into two lcm-logger logs.
void writeLogs(const std::vector<Event>& events, const std::string& control_log, const std::string& frames_log);

}  // namespace stickies::synth

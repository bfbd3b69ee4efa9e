// The aravis capture backend against the stock fake GigE camera
// (arv-fake-gv-camera-0.8 on 127.0.0.1, started by each test): open,
// configure, stream, counters; a trigger line that is not driven; a wrong
// pixel format; no camera at all; the camera killed mid-stream and started
// again. Plus the config checks and the F/~F mapping arithmetic.
//
// The camera is always opened by its address (127.0.0.1): discovery by
// serial would broadcast on every interface, and tests send nothing beyond
// loopback.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <cstring>
#include <thread>
#include <chrono>
#include <functional>
#include <vector>

#include "aravis_camera.h"
#include "aravis_config.h"
#include "aravis_pattern.h"
#include "device/exposure_map.h"
#include "fake_gv_camera.h"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/heartbeat_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "support/clock.h"

namespace stickies::capture {
namespace {

const char* kUrl = "udpm://239.255.76.67:7802?ttl=0";

AravisConfig configFor(const std::string& extra) {
  return parseAravisConfig(Config::parse("aravis:\n  device: 127.0.0.1\n  reconnect: {initial_s: 0.1, max_s: 0.5}\n" +
                                             extra,
                                         "test.yaml"));
}

/// Spins `cam` until `done()` or `timeout_s`; the longest spin(20) in ms.
double spinUntil(AravisCamera& cam, const std::function<bool()>& done, double timeout_s) {
  const int64_t end = support::monoUs() + static_cast<int64_t>(timeout_s * 1e6);
  double longest_ms = 0;
  while (!done() && support::monoUs() < end) {
    const int64_t t0 = support::monoUs();
    cam.spin(20);
    longest_ms = std::max(longest_ms, (support::monoUs() - t0) / 1e3);
  }
  return longest_ms;
}

struct Seen {
  int frames = 0, bad_size = 0, seq_jumps = 0, flat = 0;
  int64_t last_seq = -1;
  int64_t max_clock_error_us = 0;
};

CameraBackend::Sink recordInto(Seen& s, int w, int h) {
  return [&s, w, h](const CapturedFrame& f) {
    ++s.frames;
    if (f.width != w || f.height != h || f.stride < w || !f.pixels || f.meta->width != w || f.meta->height != h)
      ++s.bad_size;
    if (s.last_seq >= 0 && f.meta->seq != s.last_seq + 1) ++s.seq_jumps;
    s.last_seq = f.meta->seq;
    // The fake's diagonal ramp: never one grey level over a whole row.
    if (std::all_of(f.pixels, f.pixels + w, [&](uint8_t v) { return v == f.pixels[0]; })) ++s.flat;
    s.max_clock_error_us = std::max(s.max_clock_error_us, std::abs(support::nowUtime() - f.meta->exposure_utime));
  };
}

TEST(AravisConfigTest, DefaultsAreThePapersOperatingPoint) {
  const AravisConfig a = parseAravisConfig(Config::parse("backend: aravis", "t.yaml"));
  EXPECT_EQ(a.width, 640);
  EXPECT_EQ(a.height, 480);
  EXPECT_DOUBLE_EQ(a.exposure_us, 400.0);
  EXPECT_DOUBLE_EQ(a.gain, 16.0);
  EXPECT_EQ(a.trigger, TriggerMode::kHardware);
  EXPECT_EQ(a.trigger_source, "Line1");
  EXPECT_EQ(a.pattern_source, PatternSource::kProjectorState);
  EXPECT_TRUE(a.socket_buffer_fixed);
  EXPECT_TRUE(a.packet_resend);
}

TEST(AravisConfigTest, BadValuesNameFileAndKey) {
  auto msg = [](const std::string& y) {
    try {
      parseAravisConfig(Config::parse(y, "t.yaml"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg("aravis: {trigger: sometimes}").find("t.yaml: aravis.trigger: expected hardware, software or free_run"),
            std::string::npos);
  EXPECT_NE(msg("aravis: {pixel_format: Mono16}").find("t.yaml: aravis.pixel_format: only Mono8"), std::string::npos);
  EXPECT_NE(msg("aravis: {exposre_us: 400}").find("t.yaml: aravis.exposre_us: unknown key"), std::string::npos);
  EXPECT_NE(msg("aravis: {gige: {socket_buffer: big}}").find("t.yaml: aravis.gige.socket_buffer"), std::string::npos);
  EXPECT_NE(msg("aravis: {pattern_source: guess}").find("t.yaml: aravis.pattern_source"), std::string::npos);
  EXPECT_NE(msg("aravis: {software_trigger_hz: 100}").find("only with trigger: software"), std::string::npos);
  EXPECT_NE(msg("aravis: {stream_priority: max}").find("t.yaml: aravis.stream_priority: expected normal, high or realtime"),
            std::string::npos);
  EXPECT_NE(msg("aravis: {features: [a, b]}").find("t.yaml: aravis.features: expected a map"), std::string::npos);
  EXPECT_NE(msg("aravis: {projector_state: {predict: {rule: always}}}")
                .find("t.yaml: aravis.projector_state.predict.rule: expected off or lockstep"),
            std::string::npos);
  EXPECT_NE(msg("aravis: {projector_state: {predict: {rule: lockstep, effect_slots: 0}}}")
                .find("t.yaml: aravis.projector_state.predict.effect_slots"),
            std::string::npos);
  EXPECT_NE(msg("aravis: {projector_state: {predict: {rule: lockstep, latency: 2}}}")
                .find("t.yaml: aravis.projector_state.predict.latency: unknown key"),
            std::string::npos);
  EXPECT_FALSE(parseAravisConfig(Config::parse("backend: aravis", "t.yaml")).predict) << "off unless asked for";
  // The lock-step rule in a real-time loop is refused, naming the key; lock-step and off pass.
  const std::string predicting = "capture: {backend: aravis, aravis: {projector_state: {predict: {rule: lockstep}}}}\n";
  try {
    requireLockstepForPrediction(Config::parse(predicting + "rig: {clock: realtime}", "t.yaml"));
    ADD_FAILURE() << "lockstep prediction accepted in real time";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml: capture.aravis.projector_state.predict.rule"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(requireLockstepForPrediction(Config::parse(predicting + "rig: {clock: lockstep}", "t.yaml")));
  EXPECT_NO_THROW(requireLockstepForPrediction(Config::parse("capture: {backend: aravis}", "t.yaml")));
  const AravisConfig f = parseAravisConfig(Config::parse("aravis: {features: {ExposureAuto: 'Off', Gamma: 1.0}}", "t"));
  ASSERT_EQ(f.features.size(), 2u);
  EXPECT_EQ(f.features[0], (std::pair<std::string, std::string>("ExposureAuto", "Off")));
}

// configs/twin.yaml predicts with the rig's own lock-step latency: a loop
// command of frame s is shown from exposure ceil(s + latency_frames).
TEST(AravisConfigTest, TwinPredictsWithTheRigsLatency) {
  const Config root = Config::load(STICKIES_SOURCE_DIR "/configs/twin.yaml");
  const AravisConfig a = parseAravisConfig(root.section("capture"));
  ASSERT_TRUE(a.predict);
  EXPECT_EQ(root.section("rig").get<std::string>("clock"), "lockstep") << "the prediction's rules are lock-step's";
  EXPECT_EQ(a.predict_effect_slots, static_cast<int>(std::ceil(root.section("rig").get<double>("latency_frames"))));
  EXPECT_EQ(a.binary_per_camera, root.section("rig").get<int>("binary_per_camera"));
}

// configs/hardware/basler_acA640-750um.yaml: the camera section parses and
// says what the real rig needs (nothing opened: "first camera found" would
// broadcast a discovery on every interface).
TEST(AravisConfigTest, HardwareConfigParses) {
  const Config root = Config::load(STICKIES_SOURCE_DIR "/configs/hardware/basler_acA640-750um.yaml");
  EXPECT_EQ(root.section("capture").get<std::string>("backend"), "aravis");
  EXPECT_EQ(root.section("projector").get<std::string>("backend"), "usb");
  const AravisConfig a = parseAravisConfig(root.section("capture"));
  EXPECT_EQ(a.trigger, TriggerMode::kHardware);
  EXPECT_EQ(a.trigger_source, "Line1");
  EXPECT_DOUBLE_EQ(a.exposure_us, 400.0);
  EXPECT_DOUBLE_EQ(a.gain, 16.0);
  EXPECT_EQ(a.pattern_source, PatternSource::kLineStatus);
  ASSERT_GE(a.features.size(), 5u);
  EXPECT_EQ(a.features[0].first, "LineSelector");  // in the file's order: selectors before what they select
  EXPECT_EQ(a.features[2].first, "ChunkModeActive");
}

TEST(AravisPatternTest, ProjectorStateSlotsAndPatterns) {
  // 2400 binary frames/s, fiducial every 6th: 400 slots/s, 2.5 ms each; the
  // device reported binary frame 600 at t = 1 s. The nearest slot start
  // (device/exposure_map.h; tests/common/device has the rest).
  device::ShownHistory h;
  h.known_to = 601;
  h.known_to_utime = 1000000;
  const device::ExposureMapConfig c;
  EXPECT_EQ(device::slotAtTime(h, 1000000, c), 100);
  EXPECT_EQ(device::slotAtTime(h, 1002500, c), 101);  // one camera period later
  EXPECT_EQ(device::slotAtTime(h, 1003700, c), 101);  // mid-exposure, 1.2 ms after the trigger
  EXPECT_EQ(device::slotAtTime(h, 997500, c), 99);    // exposure before the state report
  device::ShownEntry track;
  track.mode = device::BoardMode::kTrack;
  EXPECT_EQ(device::patternInSlot(track, 100, 6), FramePattern::kF);
  EXPECT_EQ(device::patternInSlot(track, 101, 6), FramePattern::kNotF);
  device::ShownEntry init;
  init.mode = device::BoardMode::kInit;
  init.sequence_start_binary_frame = 60;
  EXPECT_EQ(device::patternInSlot(init, 10, 6), FramePattern::kWhite);
  EXPECT_EQ(device::patternInSlot(init, 13, 6), FramePattern::kArucoInv);
  EXPECT_EQ(device::patternInSlot(init, 14, 6), FramePattern::kWhite);
  device::ShownEntry blank;
  EXPECT_EQ(device::patternInSlot(blank, 3, 6), FramePattern::kBlank);
  EXPECT_EQ(patternFromLine(0b100, 2), +frame_t::PATTERN_F);
  EXPECT_EQ(patternFromLine(0b011, 2), +frame_t::PATTERN_NOT_F);
  EXPECT_EQ(simFrameId(0), 1u);
  EXPECT_EQ(simFrameId(65534), 65535u);
  EXPECT_EQ(simFrameId(65535), 1u);
}

// line_status: the chunk's line bit decides F/~F in a TRACK state the
// projector reported; before any report the frame is UNKNOWN whatever the
// line says; a frame without the chunk takes the state's pattern and is counted.
TEST(AravisPatternTest, LineStatusMapperUsesTheLineBit) {
  support::LcmEndpoint lcm(kUrl);
  support::LcmEndpoint pub(kUrl);
  const AravisConfig cfg =
      parseAravisConfig(Config::parse("aravis: {pattern_source: line_status, line_status: {bit: 3}}", "t"));
  const auto mapper = makePatternMapper(cfg, lcm, Channels{});
  frame_t meta{};
  bool retry = true;
  FrameFacts f;
  f.exposure_utime = 1000000;
  f.lines = 0b1000;
  ASSERT_TRUE(mapper->map(f, meta, &retry));
  EXPECT_FALSE(retry);
  EXPECT_EQ(meta.pattern, +frame_t::PATTERN_UNKNOWN) << "nothing reported: the line alone does not say TRACK";
  EXPECT_EQ(mapper->unknown(), 1u);
  // TRACK (seq 3) since binary frame 0, reported up to 2.5 s after the exposure.
  projector_state_t st{};
  st.shown_count = 1;
  st.shown.resize(1);
  st.shown[0].mode = projector_cmd_t::MODE_TRACK;
  st.shown[0].cmd_seq = 3;
  st.shown_known_to = 6001;
  st.shown_known_to_utime = f.exposure_utime + 2500000;
  for (int i = 0; i < 100 && meta.pattern == frame_t::PATTERN_UNKNOWN; ++i) {
    pub.publish("STICKIES_PROJECTOR_STATE", st);
    lcm.handle(20);
    ASSERT_TRUE(mapper->map(f, meta, &retry));
  }
  EXPECT_EQ(meta.pattern, +frame_t::PATTERN_F);
  EXPECT_EQ(meta.projector_cmd_seq, 3);
  f.lines = 0b0111;
  ASSERT_TRUE(mapper->map(f, meta, &retry));
  EXPECT_EQ(meta.pattern, +frame_t::PATTERN_NOT_F);
  f.lines.reset();
  f.exposure_utime += 2500;  // slot 1 of the state: ~F
  ASSERT_TRUE(mapper->map(f, meta, &retry));
  EXPECT_EQ(meta.pattern, +frame_t::PATTERN_NOT_F);
  EXPECT_EQ(mapper->unmatched(), 1u);
}

TEST(AravisStockFake, FreeRunStreamsMono8FramesWithSaneCounters) {
  test::FakeGvCamera fake("STKA1");
  ASSERT_TRUE(fake.start()) << "arv-fake-gv-camera-0.8 did not start (scripts/setup installs aravis-tools)";
  support::LcmEndpoint lcm(kUrl);
  AravisCamera cam(configFor("  trigger: free_run\n  frame_rate_hz: 100\n  gain: 1\n  stream_priority: high\n"), lcm,
                   Channels{});
  Seen s;
  cam.start(recordInto(s, 640, 480));
  const double longest = spinUntil(cam, [&] { return s.frames >= 150; }, 20.0);
  const AravisCounters c = cam.counters();
  EXPECT_GE(s.frames, 150);
  EXPECT_EQ(s.bad_size, 0);
  EXPECT_EQ(s.flat, 0);
  EXPECT_EQ(c.delivered, static_cast<uint64_t>(s.frames));
  EXPECT_EQ(c.opens, 1u);
  EXPECT_EQ(c.disconnects, 0u);
  EXPECT_EQ(c.wrong_format, 0u);
  // Loopback, 100 fps: a lost frame would show as a seq jump and an id gap;
  // allow 2% for a loaded machine, and the two must agree.
  EXPECT_LE(s.seq_jumps, s.frames / 50);
  EXPECT_LE(c.id_gaps + c.incomplete + c.timeouts, static_cast<uint64_t>(s.frames / 50));
  EXPECT_LT(s.max_clock_error_us, 500000) << "device time stamps mapped to the host clock";
  EXPECT_LT(longest, 500.0) << "spin(20) must not block";
  EXPECT_EQ(cam.dropped(), c.incomplete + c.timeouts + c.other_failed + c.wrong_format + c.unmatched + c.id_gaps);
}

// projector_state over LCM: a synthetic projector reports TRACK with a
// binary frame counter running at 2400 Hz (a slot every 24 binary frames =
// the fake's 100 fps), its command seq and fiducial corners; every frame
// gets F or ~F, the corners and a command seq; after BLANK, BLANK.
TEST(AravisStockFake, ProjectorStateGivesPatternCornersAndCommand) {
  test::FakeGvCamera fake("STKA7");
  ASSERT_TRUE(fake.start());
  support::LcmEndpoint lcm(kUrl);
  AravisCamera cam(configFor("  trigger: free_run\n  frame_rate_hz: 100\n  pattern_source: projector_state\n"
                             "  projector_state: {binary_per_camera: 24, binary_fps: 2400, report_wait_ms: 200}\n"),
                   lcm, Channels{});
  int frames = 0, f = 0, not_f = 0, blank = 0, other = 0, bad_corners = 0, no_cmd = 0;
  std::atomic<int> mode{projector_cmd_t::MODE_TRACK};
  cam.start([&](const CapturedFrame& fr) {
    ++frames;
    const int8_t p = fr.meta->pattern;
    if (p == frame_t::PATTERN_F) ++f;
    else if (p == frame_t::PATTERN_NOT_F) ++not_f;
    else if (p == frame_t::PATTERN_BLANK) ++blank;
    else ++other;
    if (mode.load() == projector_cmd_t::MODE_TRACK && p != frame_t::PATTERN_BLANK) {
      if (fr.meta->projector_corners[2][0] != 600.0 || fr.meta->projector_corners[2][1] != 500.0) ++bad_corners;
      if (fr.meta->projector_cmd_seq < 0) ++no_cmd;
    }
  });
  support::LcmEndpoint pub(kUrl);
  std::atomic<bool> stop{false};
  std::thread projector([&] {
    projector_state_t st{};
    const double quad[4][2] = {{400, 300}, {600, 300}, {600, 500}, {400, 500}};
    std::memcpy(st.fiducial_corners, quad, sizeof quad);
    const int64_t t0 = support::nowUtime();
    for (int64_t i = 0; !stop.load(); ++i) {
      st.utime = support::nowUtime();
      st.binary_frame = (st.utime - t0) * 2400 / 1000000;
      st.mode = static_cast<int8_t>(mode.load());
      st.cmd_seq = i;
      // The state shown since this binary frame, reported up to it.
      st.shown_count = 1;
      st.shown.resize(1);
      st.shown[0].mode = st.mode;
      st.shown[0].cmd_seq = i;
      st.shown[0].first_binary_frame = st.binary_frame;
      if (st.mode == projector_cmd_t::MODE_TRACK) std::memcpy(st.shown[0].fiducial_corners, quad, sizeof quad);
      st.shown_known_to = st.binary_frame + 1;
      st.shown_known_to_utime = st.utime;
      pub.publish("STICKIES_PROJECTOR_STATE", st);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  spinUntil(cam, [&] { return frames >= 5; }, 10.0);  // states heard from here on
  frames = f = not_f = blank = other = 0;
  spinUntil(cam, [&] { return frames >= 100; }, 20.0);
  const int track_frames = frames, track_f = f, track_not_f = not_f, track_blank = blank;
  mode.store(projector_cmd_t::MODE_BLANK);
  spinUntil(cam, [&] { return false; }, 0.3);  // the BLANK state arrives
  frames = f = not_f = blank = other = 0;
  spinUntil(cam, [&] { return frames >= 20; }, 10.0);
  stop.store(true);
  projector.join();
  std::printf("TRACK: %d frames, %d F, %d ~F, %d BLANK; then BLANK: %d of %d frames\n", track_frames, track_f,
              track_not_f, track_blank, blank, frames);
  EXPECT_GE(track_frames, 100);
  EXPECT_EQ(track_f + track_not_f, track_frames) << "every frame in TRACK is F or ~F";
  EXPECT_GE(track_f, 10);
  EXPECT_GE(track_not_f, 10);
  EXPECT_EQ(bad_corners, 0);
  EXPECT_EQ(no_cmd, 0);
  EXPECT_GE(frames, 20);
  EXPECT_EQ(blank, frames);
  EXPECT_EQ(other, 0);
}

// A frame whose slot the projector has not reported yet waits for the
// report (report_wait_ms, here 3 s) while spin() keeps returning on time and
// the camera's heartbeat goes on; later frames wait behind it; when the wait
// runs out the frame goes out UNKNOWN. (A spin() that waited inside the
// mapping, as it once did, blocks for the whole 3 s and fails here.)
TEST(AravisStockFake, HeartbeatGoesOnWhileAFrameWaitsForItsReport) {
  test::FakeGvCamera fake("STKA8");
  ASSERT_TRUE(fake.start());
  support::LcmEndpoint lcm(kUrl);
  AravisCamera cam(configFor("  trigger: free_run\n  frame_rate_hz: 50\n  pattern_source: projector_state\n"
                             "  projector_state: {slot_from: time, report_wait_ms: 3000}\n"),
                   lcm, Channels{});
  std::vector<int8_t> patterns;
  cam.start([&](const CapturedFrame& fr) { patterns.push_back(fr.meta->pattern); });
  // TRACK since binary frame 0, reported only up to binary frame 0, now:
  // every exposure from here on is in a slot not reported yet.
  projector_state_t st{};
  st.shown_count = 1;
  st.shown.resize(1);
  st.shown[0].mode = projector_cmd_t::MODE_TRACK;
  st.shown[0].cmd_seq = 1;
  st.shown_known_to = 1;
  st.shown_known_to_utime = support::nowUtime();
  support::LcmEndpoint pub(kUrl);
  support::LcmEndpoint listen(kUrl);
  int beats = 0;
  listen.subscribe<heartbeat_t>("STICKIES_HEARTBEAT", [&](const heartbeat_t& m, int64_t) {
    if (m.service == "capture.camera") ++beats;
  });
  // Streaming, the state heard, and 0.5 s for a frame beyond slot 0 to arrive and wait.
  // (A frame before the state was heard goes out UNKNOWN at once: no report yet.)
  spinUntil(cam, [&] {
    pub.publish("STICKIES_PROJECTOR_STATE", st);
    return cam.streaming();
  }, 15.0);
  const int64_t settle = support::monoUs() + 500000;
  while (support::monoUs() < settle) {
    pub.publish("STICKIES_PROJECTOR_STATE", st);
    cam.spin(20);
  }
  ASSERT_TRUE(cam.streaming()) << cam.lastError();
  const size_t delivered_before = patterns.size();
  const uint64_t unknown_before = cam.counters().unknown_pattern;
  listen.drain();
  beats = 0;
  // 2 s of the 3 s wait: spin() returns on time, heartbeats go on, nothing is delivered.
  double longest_ms = 0;
  const int64_t end = support::monoUs() + 2000000;
  while (support::monoUs() < end) {
    const int64_t t0 = support::monoUs();
    cam.spin(20);
    longest_ms = std::max(longest_ms, (support::monoUs() - t0) / 1e3);
    listen.drain();
  }
  EXPECT_LT(longest_ms, 200.0) << "spin(20) blocked while a frame waited for its report";
  EXPECT_GE(beats, 3) << "the camera's heartbeat (0.5 s) stopped while a frame waited";
  EXPECT_EQ(patterns.size(), delivered_before) << "a frame went out before its report or its wait's end";
  EXPECT_EQ(cam.counters().unknown_pattern, unknown_before);
  // The wait runs out: that frame goes out UNKNOWN (and the next one waits in turn).
  spinUntil(cam, [&] { return patterns.size() > delivered_before; }, 5.0);
  ASSERT_GT(patterns.size(), delivered_before);
  EXPECT_EQ(patterns.back(), +frame_t::PATTERN_UNKNOWN);
  EXPECT_EQ(cam.counters().unknown_pattern, unknown_before + 1);
}

// line_status on a camera without chunk data (the fake): the open is
// refused, naming the key, instead of every frame falling back silently.
TEST(AravisStockFake, LineStatusWithoutChunksIsRefused) {
  test::FakeGvCamera fake("STKA9");
  ASSERT_TRUE(fake.start());
  support::LcmEndpoint lcm(kUrl);
  AravisCamera cam(configFor("  trigger: free_run\n  pattern_source: line_status\n"), lcm, Channels{});
  int frames = 0;
  cam.start([&](const CapturedFrame&) { ++frames; });
  spinUntil(cam, [&] { return cam.counters().open_failures > 0; }, 10.0);
  EXPECT_GE(cam.counters().open_failures, 1u);
  EXPECT_EQ(cam.counters().opens, 0u);
  EXPECT_EQ(frames, 0);
  EXPECT_NE(cam.lastError().find("capture.aravis.pattern_source: line_status reads the F/~F line from the chunk "
                                 "'ChunkLineStatusAll'"),
            std::string::npos)
      << cam.lastError();
  EXPECT_NE(cam.lastError().find("no chunk data"), std::string::npos) << cam.lastError();
}

TEST(AravisStockFake, SoftwareTriggerAndRegionFromConfig) {
  test::FakeGvCamera fake("STKA2");
  ASSERT_TRUE(fake.start());
  support::LcmEndpoint lcm(kUrl);
  // The stock fake looks for triggers at 25 Hz: 20 Hz triggers are all answered.
  AravisCamera cam(configFor("  trigger: software\n  software_trigger_hz: 20\n  width: 320\n  height: 240\n"
                             "  offset_x: 16\n  offset_y: 8\n  gain: 2\n"),
                   lcm, Channels{});
  Seen s;
  cam.start(recordInto(s, 320, 240));
  spinUntil(cam, [&] { return s.frames >= 20; }, 15.0);
  EXPECT_GE(s.frames, 20);
  EXPECT_EQ(s.bad_size, 0);
  EXPECT_EQ(cam.counters().wrong_format, 0u);
}

TEST(AravisStockFake, UndrivenHardwareTriggerIsReportedNotFatal) {
  test::FakeGvCamera fake("STKA3");
  ASSERT_TRUE(fake.start());
  support::LcmEndpoint lcm(kUrl);
  {  // Line1 does not exist on the fake: the open fails with the list of sources.
    AravisCamera cam(configFor("  trigger: hardware\n  trigger_source: Line1\n"), lcm, Channels{});
    spinUntil(cam, [&] { return cam.counters().open_failures > 0; }, 10.0);
    EXPECT_GE(cam.counters().open_failures, 1u);
    EXPECT_NE(cam.lastError().find("TriggerSource 'Line1' is not available (the camera offers: Line0, Software)"),
              std::string::npos)
        << cam.lastError();
  }
  // Line0 exists but nothing drives it: no frames, a timeout, no disconnect.
  AravisCamera cam(configFor("  trigger: hardware\n  trigger_source: Line0\n  frame_timeout_ms: 300\n"), lcm,
                   Channels{});
  Seen s;
  cam.start(recordInto(s, 640, 480));
  const double longest = spinUntil(cam, [&] { return cam.counters().frame_timeouts >= 2; }, 10.0);
  EXPECT_EQ(s.frames, 0);
  EXPECT_EQ(cam.counters().opens, 1u);
  EXPECT_GE(cam.counters().frame_timeouts, 2u);
  EXPECT_EQ(cam.counters().disconnects, 0u) << "the probe found the camera alive";
  EXPECT_NE(cam.lastError().find("no frame for 300 ms (trigger hardware on Line0"), std::string::npos)
      << cam.lastError();
  EXPECT_LT(longest, 500.0);
}

TEST(AravisStockFake, WrongPixelFormatIsDroppedWithAClearError) {
  test::FakeGvCamera fake("STKA4");
  ASSERT_TRUE(fake.start());
  support::LcmEndpoint lcm(kUrl);
  {  // A feature override that makes the camera stream Bayer instead of Mono8.
    AravisCamera cam(configFor("  trigger: free_run\n  frame_rate_hz: 50\n  features: {PixelFormat: BayerGR8}\n"),
                     lcm, Channels{});
    Seen s;
    cam.start(recordInto(s, 640, 480));
    spinUntil(cam, [&] { return cam.counters().wrong_format >= 10; }, 15.0);
    EXPECT_EQ(s.frames, 0);
    EXPECT_GE(cam.counters().wrong_format, 10u);
    EXPECT_GE(cam.dropped(), 10u);
    EXPECT_NE(cam.lastError().find("the loop needs Mono8 640x480"), std::string::npos) << cam.lastError();
  }  // released: the fake takes one controller at a time
  // An unknown feature fails the open, naming it.
  AravisCamera bad(configFor("  trigger: free_run\n  features: {NoSuchFeature: 3}\n"), lcm, Channels{});
  spinUntil(bad, [&] { return bad.counters().open_failures > 0; }, 10.0);
  EXPECT_NE(bad.lastError().find("capture.aravis.features: the camera has no feature 'NoSuchFeature'"),
            std::string::npos)
      << bad.lastError();
}

TEST(AravisStockFake, MissingCameraKeepsSpinningAndRetriesWithBackoff) {
  support::LcmEndpoint lcm(kUrl);
  AravisCamera cam(configFor("  trigger: free_run\n"), lcm, Channels{});
  Seen s;
  cam.start(recordInto(s, 640, 480));
  const int64_t t0 = support::monoUs();
  // Each attempt waits for the GVCP retries (~2.5 s here): 7 s give two or three.
  const double longest = spinUntil(cam, [] { return false; }, 7.0);
  const double elapsed_s = (support::monoUs() - t0) / 1e6;
  const AravisCounters c = cam.counters();
  EXPECT_EQ(s.frames, 0);
  EXPECT_EQ(c.opens, 0u);
  // Backoff 0.1, 0.2, 0.4, 0.5, 0.5 ... s (x0.8-1.2) plus each attempt's own
  // GVCP timeouts: several attempts, but not a tight loop.
  EXPECT_GE(c.open_failures, 2u);
  EXPECT_LE(c.open_failures, static_cast<uint64_t>(elapsed_s / 0.08) + 1);
  EXPECT_FALSE(cam.lastError().empty());
  EXPECT_NE(cam.lastError().find("camera '127.0.0.1' not found"), std::string::npos) << cam.lastError();
  EXPECT_LT(longest, 500.0) << "spin() blocked while the connection thread tried to open";
}

TEST(AravisStockFake, KilledMidStreamIsReportedAndReconnectsToANewCamera) {
  test::FakeGvCamera fake("STKA5");
  test::FakeGvCamera again("STKA6");  // started later; outlives `cam`, which closes it at the end
  ASSERT_TRUE(fake.start());
  support::LcmEndpoint lcm(kUrl);
  AravisCamera cam(configFor("  trigger: free_run\n  frame_rate_hz: 100\n  frame_timeout_ms: 300\n"), lcm,
                   Channels{});
  Seen s;
  cam.start(recordInto(s, 640, 480));
  double longest = spinUntil(cam, [&] { return s.frames >= 50; }, 15.0);
  ASSERT_GE(s.frames, 50);
  fake.stop();  // SIGKILL mid-stream
  const int64_t killed = support::monoUs();
  longest = std::max(longest, spinUntil(cam, [&] { return cam.counters().disconnects >= 1; }, 20.0));
  const double detect_s = (support::monoUs() - killed) / 1e6;
  ASSERT_EQ(cam.counters().disconnects, 1u) << cam.lastError();
  std::printf("disconnect detected %.2f s after the kill: %s\n", detect_s, cam.lastError().c_str());
  const int before = s.frames;
  const int64_t seq_before = s.last_seq;
  // A new camera process: the backend finds it again on its own.
  ASSERT_TRUE(again.start());
  const int64_t restarted = support::monoUs();
  longest = std::max(longest, spinUntil(cam, [&] { return s.frames >= before + 1; }, 20.0));
  const int64_t first = support::monoUs();
  longest = std::max(longest, spinUntil(cam, [&] { return s.frames >= before + 50; }, 20.0));
  std::printf("first frame %.2f s after the new camera started, 49 more in %.2f s\n", (first - restarted) / 1e6,
              (support::monoUs() - first) / 1e6);
  EXPECT_GE(s.frames, before + 50);
  EXPECT_EQ(cam.counters().opens, 2u);
  EXPECT_GT(s.last_seq, seq_before) << "seq keeps growing across the reconnect";
  std::printf("streaming again %.2f s after the new camera started\n", (support::monoUs() - restarted) / 1e6);
  EXPECT_LT(longest, 500.0) << "spin() must not block on a dead camera";
}

}  // namespace
}  // namespace stickies::capture

namespace stickies::capture {
namespace {

// The service with no camera: it starts, keeps its heartbeat (and the
// camera's, DEGRADED) going, and stops cleanly on SIGTERM.
TEST(AravisService, StartsAndHeartbeatsWithNoCamera) {
  const std::string dir = ::testing::TempDir();
  const std::string cfg_path = dir + "/stk_arv_nocam.yaml";
  {
    FILE* f = std::fopen(cfg_path.c_str(), "w");
    ASSERT_TRUE(f);
    std::fputs("lcm: {url: 'udpm://239.255.76.67:7808?ttl=0', bulk_url: 'udpm://239.255.76.67:7809?ttl=0'}\n"
               "transport: {ring: /stk_arv_nocam}\n"
               "capture: {backend: aravis, aravis: {device: 127.0.0.1, trigger: free_run}}\n",
               f);
    std::fclose(f);
  }
  support::LcmEndpoint lcm("udpm://239.255.76.67:7808?ttl=0");
  int service_beats = 0, camera_beats = 0, camera_degraded = 0;
  lcm.subscribe<heartbeat_t>("STICKIES_HEARTBEAT", [&](const heartbeat_t& m, int64_t) {
    if (m.service == "capture") ++service_beats;
    if (m.service == "capture.camera") {
      ++camera_beats;
      if (m.state == heartbeat_t::DEGRADED) ++camera_degraded;
    }
  });
  const pid_t pid = fork();
  if (pid == 0) {
    execl(STICKIES_CAPTURE_BIN, STICKIES_CAPTURE_BIN, "--config", cfg_path.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  const int64_t end = support::monoUs() + 5000000;
  while (support::monoUs() < end) lcm.handle(50);
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, WNOHANG), 0) << "the service exited with no camera";
  kill(pid, SIGTERM);
  const int64_t t0 = support::monoUs();
  while (waitpid(pid, &status, WNOHANG) == 0 && support::monoUs() - t0 < 10000000)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double stop_s = (support::monoUs() - t0) / 1e6;
  if (waitpid(pid, &status, WNOHANG) == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    ADD_FAILURE() << "no exit 10 s after SIGTERM";
  }
  std::remove(cfg_path.c_str());
  std::remove("/dev/shm/stk_arv_nocam");
  std::printf("5 s without a camera: %d service heartbeats, %d camera heartbeats (%d DEGRADED); stopped %.2f s after "
              "SIGTERM\n",
              service_beats, camera_beats, camera_degraded, stop_s);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_GE(service_beats, 6);  // 2 Hz for 5 s
  EXPECT_GE(camera_degraded, 3);
}

}  // namespace
}  // namespace stickies::capture

// stickies-analyze on a synthetic run whose every number is known
// (synth_log.h): offline from lcm-logger logs, live over UDP multicast, and
// the channel table.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include <lcm/lcm-cpp.hpp>
#include <opencv2/videoio.hpp>

#include "frame_metrics.h"
#include "loop_analysis.h"
#include "sources.h"
#include "stickies/surface_t.hpp"
#include "stickies/truth_t.hpp"
#include "support/publish_counts.h"
#include "synth_log.h"
#include "util/channels.h"

namespace fs = std::filesystem;
using namespace stickies;
using nlohmann::json;

namespace {

// Percentiles of the reference: linear interpolation between closest ranks.
double refPct(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - i) * (v[i + 1] - v[i]) : v[i];
}
double refMean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}
double refMax(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

constexpr double kTol = 1e-9;  // the analysis and the reference interpolate the same way

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("stickies-analyze-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

json offlineReport(const synth::Spec& spec, synth::Truth* truth, const fs::path& dir,
                   analyze::LoopAnalysis** keep = nullptr) {
  const auto events = synth::makeEvents(spec, truth);
  synth::writeLogs(events, (dir / "control.lcmlog").string(), (dir / "frames.lcmlog").string());
  static std::unique_ptr<analyze::LoopAnalysis> held;
  held = std::make_unique<analyze::LoopAnalysis>(analyze::Options{});
  analyze::readLogs(*held, dir / "control.lcmlog", dir / "frames.lcmlog");
  if (keep) *keep = held.get();
  return held->report();
}

void expectRms(const json& j, const std::vector<double>& v, const char* what) {
  SCOPED_TRACE(what);
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(j["n"].get<size_t>(), v.size());
  EXPECT_NEAR(j["mean"].get<double>(), refMean(v), kTol);
  EXPECT_NEAR(j["p50"].get<double>(), refPct(v, 0.5), kTol);
  EXPECT_NEAR(j["p95"].get<double>(), refPct(v, 0.95), kTol);
  EXPECT_NEAR(j["max"].get<double>(), refMax(v), kTol);
}

void expectLatency(const json& j, const std::vector<double>& v, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(j["n"].get<size_t>(), v.size());
  EXPECT_NEAR(j["p50"].get<double>(), refPct(v, 0.5), kTol);
  EXPECT_NEAR(j["p99"].get<double>(), refPct(v, 0.99), kTol);
  EXPECT_NEAR(j["max"].get<double>(), refMax(v), kTol);
}

}  // namespace

TEST(Analyze, SyntheticRunEveryField) {
  const fs::path dir = tempDir("offline");
  synth::Truth t;
  analyze::LoopAnalysis* a = nullptr;
  const json r = offlineReport({}, &t, dir, &a);

  EXPECT_EQ(r["frames"], 400);
  EXPECT_EQ(r["tracking_phase_frames"], 380);
  // Tracked: the fiducial tracked it and the loss detector trusts it; not
  // 100, 101 (no answer), 150 (dropped), 300..304 (FAILED).
  EXPECT_EQ(r["tracked_frames"], 372);
  // 3 px at 200..219 while the TRACK commands of 198..217 were shown.
  EXPECT_EQ(r["misaligned_shown_frames"], 20);
  EXPECT_EQ(r["dropped_frames"], 3);  // 100, 101 (no messages), 150 (FRAME_DROPPED)
  EXPECT_EQ(r["lost_frames"], 5);     // 300..304
  EXPECT_EQ(r["reinit_frames"], 0);
  EXPECT_EQ(r["missing_seqs"], 0);

  // Hand-checkable pieces of the constructed values.
  EXPECT_EQ(t.alignment.size(), 380u);
  EXPECT_EQ(t.visual.size(), 372u);  // 380 - 100,101 - 150 - 300..304
  EXPECT_EQ(t.surface_err.size(), 377u);
  EXPECT_DOUBLE_EQ(r["alignment_rms_px"]["max"].get<double>(), 3.0);
  EXPECT_NEAR(r["tracking_rms_px"]["surface"]["p95"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(r["tracking_rms_px"]["fiducial"]["max"].get<double>(), 0.4, 1e-9);
  expectRms(r["alignment_rms_px"], t.alignment, "alignment");
  expectRms(r["visual_rms_px"], t.visual, "visual");
  // As shown: every tracking frame but the last (its command's interval had not ended).
  std::vector<double> shown;
  for (double v : t.shown)
    if (!std::isnan(v)) shown.push_back(v);
  EXPECT_EQ(shown.size(), 379u);
  EXPECT_DOUBLE_EQ(r["alignment_shown_px"]["max"].get<double>(), 3.25);
  expectRms(r["alignment_shown_px"], shown, "alignment as shown");
  expectRms(r["tracking_rms_px"]["surface"], t.surface_err, "tracking surface");
  expectRms(r["tracking_rms_px"]["fiducial"], t.fiducial_err, "tracking fiducial");

  for (const char* k : {"capture_to_command", "capture", "surface_in", "surface", "fiducial_in", "fiducial",
                        "controller_in", "controller", "projector"})
    expectLatency(r["latency_ms"][k], t.stage_ms[k], k);
  // capture_to_command = 300+7*(s%3) + 40 + 200+10*(s%10) + 30 + 100+5*(s%7) + 20 + 50 + 80+4*(s%5) us
  // max at s = 209 (s%3 = 2, s%10 = 9, s%7 = 6, s%5 = 4): 970 us
  EXPECT_NEAR(r["latency_ms"]["capture_to_command"]["max"].get<double>(), 0.970, 1e-9);

  // Gaps: no command at 100-101, HOLD at 150, 3 px at 200-219, HOLD at 300-304.
  const json& g = r["gaps"];
  ASSERT_EQ(g.size(), 4u) << g.dump();
  const int starts[] = {100, 150, 200, 300}, lens[] = {2, 1, 20, 5};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(g[i]["frames"], lens[i]);
    EXPECT_NEAR(g[i]["start_s"].get<double>(), starts[i] * 0.0025, 1e-12);
    EXPECT_NEAR(g[i]["end_s"].get<double>(), (starts[i] + lens[i] - 1) * 0.0025, 1e-12);
  }

  EXPECT_EQ(r["init"]["frames"], 20);
  EXPECT_EQ(r["init"]["attempts"], 2);
  EXPECT_EQ(r["init"]["first_templates_seq"], 15);

  const json& m = r["messages"];
  for (const auto& [ch, n] : t.count) {
    SCOPED_TRACE(ch);
    ASSERT_TRUE(m.contains(ch));
    EXPECT_EQ(m[ch]["count"], n);
    EXPECT_EQ(m[ch]["malformed"], t.malformed.count(ch) ? t.malformed.at(ch) : 0);
  }
  EXPECT_EQ(m["STICKIES_SURFACE"]["malformed"], 1);
  EXPECT_EQ(m["STICKIES_FIDUCIAL"]["malformed"], 1);
  EXPECT_EQ(m["STICKIES_TRUTH"]["malformed"], 1);
  EXPECT_EQ(m["STICKIES_TRUTH"]["count"], 401);
  EXPECT_EQ(m["SOMETHING_ELSE"]["count"], 1);
  EXPECT_EQ(m["STICKIES_SIM_CAMERA"]["count"], 0);  // listed though never seen

  EXPECT_EQ(r["run"]["clock"], "lockstep");
  EXPECT_EQ(r["run"]["camera_fps"], 400.0);
  EXPECT_EQ(r["run"]["latency_frames"], 1.5);
  EXPECT_EQ(r["run"]["seed"], 42);
  EXPECT_EQ(r["run"]["ended"], true);
  EXPECT_FALSE(r["ok"].get<bool>());  // malformed messages, 8 of 380 frames dropped/lost, p95 = 3 px
  EXPECT_GE(r["ok_reasons"].size(), 2u);

  // Outputs: report, one CSV row per frame, images.
  a->writeOutputs(dir / "out");
  std::ifstream in(dir / "out" / "report.json");
  const json back = json::parse(in);
  EXPECT_EQ(back, r);
  std::ifstream csv(dir / "out" / "frames.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 401);
  {  // the as-shown columns: frame 250 (command 248, reported with 247 by frame 251) and the last frame (none)
    std::ifstream c2(dir / "out" / "frames.csv");
    std::string header, row, r250, r399;
    std::getline(c2, header);
    EXPECT_NE(header.find(",alignment_shown,alignment_shown_max"), std::string::npos) << header;
    while (std::getline(c2, row)) {
      if (row.rfind("250,", 0) == 0) r250 = row;
      if (row.rfind("399,", 0) == 0) r399 = row;
    }
    const double a250 = 0.5 + 0.125 * (250 % 5) + 0.25;
    char want[64];
    std::snprintf(want, sizeof want, ",%.6g,%.6g", a250, a250 + 0.1);
    // tracked, misaligned_shown follow the two as-shown columns, then the
    // command seen (the synthetic run shows frame s's command at s + 2, 6
    // binary frames long; frame 399's display never ended: -1).
    EXPECT_NE(header.find(",alignment_shown,alignment_shown_max,tracked,misaligned_shown"), std::string::npos) << header;
    const std::string want250 = std::string(want) + ",1,0,2,6";
    EXPECT_TRUE(r250.size() > want250.size() && r250.compare(r250.size() - want250.size(), std::string::npos, want250) == 0)
        << r250 << " should end with " << want250;
    const std::string want399 = ",nan,nan,1,0,2,-1";
    EXPECT_TRUE(r399.size() > want399.size() &&
                r399.compare(r399.size() - want399.size(), std::string::npos, want399) == 0)
        << r399;
  }
  const fs::path video = fs::exists(dir / "out" / "observer.mp4") ? dir / "out" / "observer.mp4" : dir / "out" / "observer.avi";
  cv::VideoCapture cap(video.string());
  ASSERT_TRUE(cap.isOpened()) << video;
  int vframes = 0;
  for (cv::Mat m; cap.read(m);) ++vframes;
  EXPECT_EQ(vframes, 100);  // every 4th of 400 frames
  int cams = 0, obs = 0;
  for (const auto& e : fs::directory_iterator(dir / "out")) {
    const std::string n = e.path().filename().string();
    cams += n.rfind("camera_", 0) == 0;
    obs += n.rfind("observer_", 0) == 0;
  }
  EXPECT_EQ(cams, 3);
  EXPECT_EQ(obs, 3);
}

// A record the logger missed is a gap in the log, not a frame the loop
// dropped: the fiducial tracker's answer for the same seq shows that the
// surface tracker handled it.
TEST(Analyze, RecordMissingFromTheLogIsNotADroppedFrame) {
  synth::Truth t;
  auto events = synth::makeEvents({}, &t);
  int removed = 0;
  std::erase_if(events, [&](const synth::Event& e) {
    if (e.channel != "STICKIES_SURFACE") return false;
    surface_t m;
    if (m.decode(e.bytes.data(), 0, static_cast<int>(e.bytes.size())) < 0) return false;
    if (m.seq < 250 || m.seq >= 260) return false;
    ++removed;
    return true;
  });
  ASSERT_EQ(removed, 10);
  analyze::LoopAnalysis a(analyze::Options{});
  for (const auto& e : events) a.addEvent(e.channel, e.utime, e.bytes.data(), e.bytes.size());
  const json r = a.report();
  EXPECT_EQ(r["dropped_frames"], 3) << "only the loop's own drops: 100, 101, 150";
  EXPECT_EQ(r["tracked_frames"], 372);
}

// log.records_missing: what the publishers counted (support/publish_counts.h)
// minus what the log holds, per channel; a URL with no channel in the log
// (the bulk URL when its log was not read) is left out.
TEST(Analyze, RecordsMissingFromThePublishersCounts) {
  const fs::path dir = tempDir("counts");
  synth::Truth t;
  const auto events = synth::makeEvents({}, &t);
  std::map<std::string, int64_t> logged;
  for (const auto& e : events) ++logged[e.channel];
  {
    support::PublishCounts rig(dir.string(), "rig_sim", "udpm://239.255.76.67:7667?ttl=0");
    for (int64_t i = 0; i < logged["STICKIES_TRUTH"] + 7; ++i) rig.count("STICKIES_TRUTH");
    support::PublishCounts surface(dir.string(), "surface_tracker", "udpm://239.255.76.67:7667?ttl=0");
    for (int64_t i = 0; i < logged["STICKIES_SURFACE"]; ++i) surface.count("STICKIES_SURFACE");
    support::PublishCounts other(dir.string(), "tool", "udpm://239.255.76.67:9999?ttl=0");
    for (int i = 0; i < 50; ++i) other.count("SOME_OTHER_CHANNEL");
  }
  analyze::Options opt;
  opt.publish_counts_dir = dir.string();
  analyze::LoopAnalysis a(opt);
  for (const auto& e : events) a.addEvent(e.channel, e.utime, e.bytes.data(), e.bytes.size());
  const json r = a.report();
  const json& log = r["log"];
  EXPECT_EQ(log["publish_counts"]["STICKIES_TRUTH"], logged["STICKIES_TRUTH"] + 7);
  EXPECT_EQ(log["records_missing"]["STICKIES_TRUTH"], 7);
  EXPECT_EQ(log["records_missing"]["STICKIES_SURFACE"], 0);
  EXPECT_FALSE(log["records_missing"].contains("SOME_OTHER_CHANNEL")) << log.dump();
  EXPECT_EQ(log["records_missing_total"], 7);
  EXPECT_FALSE(r["ok"].get<bool>());
  bool named = false;
  for (const auto& why : r["ok_reasons"]) named |= why.get<std::string>().find("not in the log") != std::string::npos;
  EXPECT_TRUE(named) << r["ok_reasons"].dump();

  analyze::LoopAnalysis unknown(analyze::Options{});
  EXPECT_TRUE(unknown.report()["log"]["records_missing"].is_null()) << "no counts: unknown, not 0";
  fs::remove_all(dir);
}

TEST(Analyze, ArrivalOrderDoesNotChangeTheReport) {
  synth::Truth t;
  auto events = synth::makeEvents({}, &t);
  analyze::LoopAnalysis inorder(analyze::Options{}), shuffled(analyze::Options{});
  for (const auto& e : events) inorder.addEvent(e.channel, e.utime, e.bytes.data(), e.bytes.size());
  // Keep the run_t START first (it names the channels); shuffle the rest.
  std::mt19937 rng(7);
  std::shuffle(events.begin() + 1, events.end(), rng);
  for (const auto& e : events) shuffled.addEvent(e.channel, 0, e.bytes.data(), e.bytes.size());
  EXPECT_EQ(inorder.report(), shuffled.report());
}

TEST(Analyze, ChannelNamesFromTheRunConfig) {
  const fs::path dir = tempDir("renamed");
  synth::Spec spec;
  spec.truth_channel = "MY_TRUTH";
  synth::Truth t;
  const json r = offlineReport(spec, &t, dir);
  EXPECT_EQ(r["frames"], 400);
  EXPECT_EQ(r["tracked_frames"], 372);
  EXPECT_EQ(r["messages"]["MY_TRUTH"]["count"], 401);
  EXPECT_EQ(r["messages"]["MY_TRUTH"]["malformed"], 1);
  expectRms(r["alignment_rms_px"], t.alignment, "alignment");

  // With an explicit config, the run's config is not used: no truth found,
  // frames come from frame_t.
  analyze::Options o;
  o.channels_from_run = false;
  analyze::LoopAnalysis a(o);
  analyze::readLogs(a, dir / "control.lcmlog", std::nullopt);
  const json r2 = a.report();
  EXPECT_EQ(r2["has_truth"], false);
  EXPECT_EQ(r2["frames"], 400);
  EXPECT_EQ(r2["alignment_rms_px"]["n"], 0);
}

TEST(Analyze, GarbageOnEveryChannelIsCountedNotFatal) {
  analyze::LoopAnalysis a(analyze::Options{});
  std::mt19937 rng(3);
  int n = 0;
  for (const auto& [key, member] : Channels::table()) {
    const std::string ch = Channels{}.*member;
    for (int len : {0, 1, 7, 8, 9, 64, 5000}) {
      std::vector<uint8_t> b(static_cast<size_t>(len));
      for (auto& x : b) x = static_cast<uint8_t>(rng());
      a.addEvent(ch, 0, b.data(), b.size());
      ++n;
    }
  }
  const json r = a.report();
  int64_t malformed = 0, count = 0;
  for (const auto& [ch, c] : r["messages"].items()) {
    malformed += c["malformed"].get<int64_t>();
    count += c["count"].get<int64_t>();
  }
  EXPECT_EQ(count, n);
  EXPECT_EQ(malformed, n);
  EXPECT_EQ(r["frames"], 0);
  EXPECT_FALSE(r["ok"].get<bool>());
}

TEST(Analyze, LiveGivesTheSameReport) {
  const std::string url = "udpm://239.255.76.67:7699?ttl=0&recv_buf_size=8388608";
  {
    lcm::LCM probe(url);
    if (!probe.good()) GTEST_SKIP() << "no UDP multicast here (" << url << ")";
  }
  synth::Truth t;
  const auto events = synth::makeEvents({}, &t);
  analyze::LoopAnalysis offline(analyze::Options{});
  for (const auto& e : events) offline.addEvent(e.channel, e.utime, e.bytes.data(), e.bytes.size());

  // UDP multicast drops datagrams when the machine is overloaded (other
  // builds): a lost message changes the report, so a mismatch is retried
  // with slower publishing before it counts as a failure.
  const json a = offline.report();
  json b;
  std::string why;
  for (int attempt = 0, slow = 1; attempt < 3; ++attempt, slow *= 4) {
    analyze::LoopAnalysis live(analyze::Options{});
    analyze::LiveOptions lo;
    lo.url = lo.bulk_url = url;
    lo.timeout_s = 5;
    lo.linger_s = 0.3;
    std::thread listener([&] { why = analyze::runLive(live, lo); });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    {
      lcm::LCM pub(url);
      ASSERT_TRUE(pub.good());
      for (const auto& e : events) {
        ASSERT_EQ(pub.publish(e.channel, e.bytes.data(), static_cast<unsigned>(e.bytes.size())), 0);
        std::this_thread::sleep_for(std::chrono::microseconds(slow * (e.bytes.size() > 10000 ? 400 : 30)));
      }
    }
    listener.join();
    b = live.report();
    if (why == "end" && a == b) break;
    std::fprintf(stderr, "live attempt %d: %s, %s; retrying slower\n", attempt + 1, why.c_str(),
                 a == b ? "same report" : "different report (lost datagrams?)");
  }
  EXPECT_EQ(why, "end");
  EXPECT_EQ(a, b) << "offline:\n" << a.dump(1) << "\nlive:\n" << b.dump(1);
}

TEST(Analyze, LiveStopsOnSilenceAndOnRequest) {
  const std::string url = "udpm://239.255.76.67:7699?ttl=0";
  {
    lcm::LCM probe(url);
    if (!probe.good()) GTEST_SKIP() << "no UDP multicast here";
  }
  analyze::LoopAnalysis a(analyze::Options{});
  analyze::LiveOptions lo;
  lo.url = lo.bulk_url = url;
  lo.timeout_s = 0.2;
  EXPECT_EQ(analyze::runLive(a, lo), "timeout");
  std::atomic<bool> stop{true};
  lo.stop = &stop;
  lo.timeout_s = 10;
  EXPECT_EQ(analyze::runLive(a, lo), "stopped");
}

TEST(Channels, DefaultsOverridesAndErrors) {
  Channels d = parseChannels(Config());
  EXPECT_EQ(d.frame, "STICKIES_FRAME");
  EXPECT_EQ(d.sim_camera, "STICKIES_SIM_CAMERA");
  EXPECT_EQ(d.supervisor, "STICKIES_SUPERVISOR");
  EXPECT_EQ(d.mode_request, "STICKIES_MODE_REQUEST");
  EXPECT_EQ(d.supervisor_request, "STICKIES_SUPERVISOR_REQUEST");
  EXPECT_EQ(d.clock_sync, "STICKIES_CLOCK_SYNC");
  EXPECT_EQ(d.clock_offset, "STICKIES_CLOCK_OFFSET");
  EXPECT_EQ(Channels::table().size(), 21u);
  Config c = Config::parse("lcm:\n  channels:\n    truth: T2\n", "sim.yaml");
  EXPECT_EQ(parseChannels(c).truth, "T2");
  EXPECT_EQ(parseChannels(c).surface, "STICKIES_SURFACE");
  try {
    parseChannels(Config::parse("lcm:\n  channels:\n    truht: X\n", "sim.yaml"));
    FAIL() << "unknown key accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.yaml: lcm.channels.truht"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseChannels(Config::parse("lcm:\n  channels:\n    truth: STICKIES_FRAME\n", "s.yaml")), ConfigError);
  EXPECT_THROW(parseChannels(Config::parse("lcm:\n  channels:\n    truth: ''\n", "s.yaml")), ConfigError);
  EXPECT_THROW(parseChannels(Config::parse("lcm:\n  channels: 3\n", "s.yaml")), ConfigError);
}

// lcm_coretypes.h decodes doubles through an int64_t*: without
// -fno-strict-aliasing (stickies_lcmtypes sets it) GCC -O2 returned the
// value-initialised 0 for a decoded scalar double.
TEST(LcmTypes, DecodedScalarDoubleIsNotFoldedAway) {
  stickies::truth_t t{};
  t.seq = 3;
  t.alignment_rms_px = 2.5;
  std::vector<uint8_t> b(static_cast<size_t>(t.getEncodedSize()));
  ASSERT_EQ(t.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  stickies::truth_t m{};
  ASSERT_EQ(m.decode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  EXPECT_EQ(m.alignment_rms_px, 2.5);
}


// frames.csv and the report's summaries are read by scripts (plot_loop.py,
// faults, soak): the metric table must keep their names and order.
TEST(Analyze, MetricTableIsTheCsvAndReportContract) {
  const char* columns =
      "seq,t_s,pattern,tracking,truth_surface_tl_x,truth_surface_tl_y,truth_fiducial_tl_x,truth_fiducial_tl_y,"
      "surface_tl_x,surface_tl_y,fiducial_tl_x,fiducial_tl_y,alignment_rms,visual_rms,surface_err,fiducial_err,"
      "capture_ms,surface_in_ms,surface_ms,fiducial_in_ms,fiducial_ms,controller_in_ms,controller_ms,projector_ms,"
      "capture_to_command_ms,track_cmd,dropped,lost,gap,exposure_utime"
      ",alignment_shown,alignment_shown_max,tracked,misaligned_shown,shown_cmd_age,shown_binary_frames";
  std::string header;
  for (const auto& m : analyze::frameMetrics()) header += (header.empty() ? "" : ",") + std::string(m.column);
  EXPECT_EQ(header, columns);

  const fs::path dir = tempDir("metric_table");
  const json r = offlineReport({}, nullptr, dir);
  int summarized = 0;
  for (const auto& m : analyze::frameMetrics()) {
    if (m.summary == analyze::Summary::kNone) {
      EXPECT_STREQ(m.report_key, "") << m.column;
      continue;
    }
    ++summarized;
    const json& s = r.at(json::json_pointer(m.report_key));
    EXPECT_TRUE(s.contains("n") && s.contains("p50") && s.contains("max")) << m.report_key;
    EXPECT_EQ(s.contains("p99"), m.summary == analyze::Summary::kLatency) << m.report_key;
    EXPECT_EQ(s.contains("p95"), m.summary == analyze::Summary::kError) << m.report_key;
  }
  EXPECT_EQ(summarized, 14);  // 5 px errors, 9 latencies
  EXPECT_EQ(r["latency_ms"].size(), 9u);
  EXPECT_EQ(r["tracking_rms_px"].size(), 2u);
}

// rig_sim::parseSimConfig (services/rig_sim/sim_config.h): the rig_sim settings,
// the command-line shorthands (rig.motion, rig.trajectory, rig.texture,
// rig.camera_motion) and errors that name the file and the key.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "sim_config.h"

namespace stickies::rig_sim {
namespace {

namespace fs = std::filesystem;
using rig::Trajectory;

const char* kFile = "configs/loop-test.yaml";

Config config(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  Config c = Config::parse(yaml, kFile);
  for (const std::string& s : sets) c.applyOverride(s);
  return c;
}

SimConfig parse(const std::vector<std::string>& sets, const std::string& yaml = "{}") {
  Config c = config(yaml, sets);
  return parseSimConfig(c);
}

/// The ConfigError message of parsing, or "" when it parses.
std::string errorOf(const std::vector<std::string>& sets, const std::string& yaml = "{}") {
  try {
    parse(sets, yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

::testing::AssertionResult Names(const std::string& msg, const std::string& key) {
  if (msg.empty()) return ::testing::AssertionFailure() << "no error (expected one naming " << key << ")";
  if (msg.find(kFile) == std::string::npos)
    return ::testing::AssertionFailure() << "'" << msg << "' does not name the file " << kFile;
  if (msg.find(key) == std::string::npos)
    return ::testing::AssertionFailure() << "'" << msg << "' does not name the key " << key;
  return ::testing::AssertionSuccess();
}

class TempDir {
 public:
  TempDir() {
    std::string t = (fs::temp_directory_path() / "stickies-simcfg-XXXXXX").string();
    path_ = mkdtemp(t.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

fs::path writeCsv(const fs::path& dir) {
  const fs::path p = dir / "traj.csv";
  std::ofstream(p) << "t_s,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg\n0,0,0,0,0,0,0\n1,10,0,0,0,0,0\n2,10,5,0,0,0,0\n";
  return p;
}

// ---- defaults and plain keys -------------------------------------------

TEST(SimConfig, Defaults) {
  const SimConfig s = parse({});
  EXPECT_EQ(s.clock, "lockstep");
  EXPECT_DOUBLE_EQ(s.camera_fps, 400.0);
  EXPECT_EQ(s.binary_per_camera, 6);
  EXPECT_DOUBLE_EQ(s.latency_frames, 1.5);
  EXPECT_DOUBLE_EQ(s.content_share, 5.0 / 6.0);
  EXPECT_EQ(s.rig.plane_motion.kind(), Trajectory::Kind::kStatic);
  EXPECT_EQ(s.rig.camera_motion.kind(), Trajectory::Kind::kStatic);
  EXPECT_EQ(s.seed, 1);
}

TEST(SimConfig, PlainKeys) {
  const SimConfig s = parse({"rig.clock=realtime", "rig.camera_fps=750", "rig.binary_per_camera=4",
                             "rig.latency_frames=2", "rig.observer_every=0", "rig.hold_s=0", "run.duration_s=0.5",
                             "run.seed=7", "rig.camera_ring=/stk_x", "rig.ring_slots=4"});
  EXPECT_EQ(s.clock, "realtime");
  EXPECT_DOUBLE_EQ(s.camera_fps, 750.0);
  EXPECT_EQ(s.binary_per_camera, 4);
  EXPECT_DOUBLE_EQ(s.content_share, 0.75);
  EXPECT_DOUBLE_EQ(s.latency_frames, 2.0);
  EXPECT_EQ(s.observer_every, 0);
  EXPECT_DOUBLE_EQ(s.hold_s, 0.0);
  EXPECT_DOUBLE_EQ(s.duration_s, 0.5);
  EXPECT_EQ(s.seed, 7);
  EXPECT_EQ(s.rig.render.seed, 7u) << "run.seed seeds the renderer's noise";
  EXPECT_EQ(s.camera_ring, "/stk_x");
  EXPECT_EQ(s.ring_slots, 4);
}

// ---- shorthands ---------------------------------------------------------

TEST(SimConfig, MotionStringShorthand) {
  for (const auto& [name, kind] : {std::pair{"static", Trajectory::Kind::kStatic},
                                   std::pair{"circular", Trajectory::Kind::kCircular},
                                   std::pair{"shake", Trajectory::Kind::kShake},
                                   std::pair{"spin", Trajectory::Kind::kSpin},
                                   std::pair{"random", Trajectory::Kind::kRandom}}) {
    const SimConfig s = parse({std::string("rig.motion=") + name});
    EXPECT_EQ(s.rig.plane_motion.kind(), kind) << name;
    EXPECT_EQ(s.rig.camera_motion.kind(), Trajectory::Kind::kStatic) << name << ": the camera does not move";
  }
  // The defaults of the named motion: circular is 4 Hz, 20 mm.
  const SimConfig c = parse({"rig.motion=circular"});
  EXPECT_NEAR(c.rig.plane_motion.at(0.0).translation_mm.x(), 20.0, 1e-9);
  EXPECT_NEAR(c.rig.plane_motion.at(0.0625).translation_mm.y(), 20.0, 1e-9);  // a quarter turn at 4 Hz
}

TEST(SimConfig, MotionMapShorthand) {
  const SimConfig s = parse({"rig.motion={type: circular, radius_mm: 30, frequency_hz: 2}"});
  EXPECT_EQ(s.rig.plane_motion.kind(), Trajectory::Kind::kCircular);
  EXPECT_NEAR(s.rig.plane_motion.at(0.0).translation_mm.x(), 30.0, 1e-9);
  EXPECT_NEAR(s.rig.plane_motion.at(0.125).translation_mm.y(), 30.0, 1e-9);  // a quarter turn at 2 Hz
  // In the file, too.
  const SimConfig f = parse({}, "rig:\n  motion: {type: shake, amplitude_mm: 5}\n");
  EXPECT_EQ(f.rig.plane_motion.kind(), Trajectory::Kind::kShake);
}

TEST(SimConfig, MotionShorthandReplacesPlaneMotion) {
  const SimConfig s = parse({"rig.motion=spin"}, "rig:\n  plane:\n    motion: {type: circular}\n");
  EXPECT_EQ(s.rig.plane_motion.kind(), Trajectory::Kind::kSpin);
}

TEST(SimConfig, ShorthandsAreRemovedFromTheConfig) {
  Config c = config("{}", {"rig.motion=shake", "rig.camera_motion=circular"});
  parseSimConfig(c);
  EXPECT_FALSE(c.node()["rig"]["motion"]) << "rig.motion was rewritten into rig.plane.motion";
  EXPECT_FALSE(c.node()["rig"]["camera_motion"]);
  EXPECT_EQ(c.node()["rig"]["plane"]["motion"]["type"].as<std::string>(), "shake");
  EXPECT_EQ(c.node()["rig"]["camera"]["motion"]["type"].as<std::string>(), "circular");
  // Parsing the rewritten config again gives the same result.
  const SimConfig again = parseSimConfig(c);
  EXPECT_EQ(again.rig.plane_motion.kind(), Trajectory::Kind::kShake);
  EXPECT_EQ(again.rig.camera_motion.kind(), Trajectory::Kind::kCircular);
}

TEST(SimConfig, TrajectoryShorthand) {
  TempDir dir;
  const fs::path csv = writeCsv(dir.path());
  const SimConfig s = parse({"rig.trajectory=" + csv.string()});
  ASSERT_EQ(s.rig.plane_motion.kind(), Trajectory::Kind::kSamples);
  EXPECT_EQ(s.rig.plane_motion.samples().size(), 3u);
  EXPECT_NEAR(s.rig.plane_motion.at(0.5).translation_mm.x(), 5.0, 1e-9);
  EXPECT_NEAR(s.rig.plane_motion.at(9.0).translation_mm.y(), 5.0, 1e-9) << "clamped after the last row";
}

TEST(SimConfig, TrajectoryShorthandRelativeToTheWorkingDirectory) {
  TempDir dir;
  writeCsv(dir.path());
  const fs::path old = fs::current_path();
  fs::current_path(dir.path());
  std::string err;
  Trajectory::Kind kind = Trajectory::Kind::kStatic;
  try {
    kind = parse({"rig.trajectory=traj.csv"}).rig.plane_motion.kind();
  } catch (const ConfigError& e) {
    err = e.what();
  }
  fs::current_path(old);
  EXPECT_EQ(err, "");
  EXPECT_EQ(kind, Trajectory::Kind::kSamples);
}

TEST(SimConfig, TextureShorthand) {
  const SimConfig s = parse({"rig.texture=/usr/share/some/texture.png"});
  EXPECT_EQ(s.rig.texture_path, "/usr/share/some/texture.png");
  // A relative path is made absolute against the working directory.
  const SimConfig r = parse({"rig.texture=textures/../paper.png"});
  EXPECT_EQ(fs::path(r.rig.texture_path), (fs::current_path() / "paper.png").lexically_normal());
}

TEST(SimConfig, CameraMotionShorthand) {
  const SimConfig s = parse({"rig.camera_motion=shake"});
  EXPECT_EQ(s.rig.camera_motion.kind(), Trajectory::Kind::kShake);
  EXPECT_EQ(s.rig.plane_motion.kind(), Trajectory::Kind::kStatic) << "the sheet does not move";
  const SimConfig m = parse({"rig.camera_motion={type: circular, radius_mm: 3}", "rig.motion=spin"});
  EXPECT_EQ(m.rig.camera_motion.kind(), Trajectory::Kind::kCircular);
  EXPECT_NEAR(m.rig.camera_motion.at(0.0).translation_mm.x(), 3.0, 1e-9);
  EXPECT_EQ(m.rig.plane_motion.kind(), Trajectory::Kind::kSpin);
}

// ---- errors name the file and the key -----------------------------------

TEST(SimConfig, ShorthandErrorsNameTheKey) {
  EXPECT_TRUE(Names(errorOf({"rig.motion=[1, 2]"}), "rig.motion"));
  EXPECT_TRUE(Names(errorOf({"rig.camera_motion=[shake]"}), "rig.camera_motion"));
  EXPECT_TRUE(Names(errorOf({"rig.trajectory={a: 1}"}), "rig.trajectory"));
  EXPECT_TRUE(Names(errorOf({"rig.texture=[a.png]"}), "rig.texture"));
  // What the shorthand expands to is checked like rig.plane.motion itself.
  EXPECT_TRUE(Names(errorOf({"rig.motion=wobble"}), "wobble"));
  EXPECT_TRUE(Names(errorOf({"rig.motion=wobble"}), "motion.type"));
  EXPECT_TRUE(Names(errorOf({"rig.motion={type: circular, radius: 3}"}), "radius"));
  EXPECT_TRUE(Names(errorOf({"rig.camera_motion=wobble"}), "camera.motion.type"));
  EXPECT_TRUE(Names(errorOf({"rig.motion={type: spin, amplitude_deg: 95}"}), "amplitude_deg"));
  const std::string missing = errorOf({"rig.trajectory=/nonexistent/dir/traj.csv"});
  EXPECT_TRUE(Names(missing, "motion.path"));
  EXPECT_TRUE(Names(missing, "/nonexistent/dir/traj.csv"));
}

TEST(SimConfig, BadValuesNameTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"rig.camera_fps=-1", "rig.camera_fps"},
      {"rig.camera_fps=0", "rig.camera_fps"},
      {"rig.camera_fps=abc", "rig.camera_fps"},
      {"rig.camera_fps=6000", "rig.camera_fps"},
      {"rig.clock=sometimes", "rig.clock"},
      {"rig.binary_per_camera=0", "rig.binary_per_camera"},
      {"rig.latency_frames=-0.5", "rig.latency_frames"},
      {"rig.latency_frames=51", "rig.latency_frames"},
      {"rig.device_latency_us=-1", "rig.device_latency_us"},
      {"rig.device_latency_us=nan", "rig.device_latency_us"},
      {"rig.lockstep_timeout_ms=0", "rig.lockstep_timeout_ms"},
      {"rig.camera_ring=no_slash", "rig.camera_ring"},
      {"rig.ring_slots=2", "rig.ring_slots"},
      {"rig.observer_every=-1", "rig.observer_every"},
      {"rig.hold_s=-1", "rig.hold_s"},
      {"run.duration_s=0", "run.duration_s"},
      {"run.seed=x", "run.seed"},
      {"projector.content.width=4", "projector.content.width"},
      {"rig.camera.width_px=-5", "rig.camera.width_px"},
      {"rig.plane.typo=1", "rig.plane.typo"},
      {"rig.camera.typo=1", "rig.camera.typo"},
  };
  for (const auto& [set, key] : cases) EXPECT_TRUE(Names(errorOf({set}), key)) << "--set " << set;
}

// configs/sim.yaml: "an unknown key is an error that names the file and the
// key". The rig section's own keys are not checked: a typo is silently
// ignored and the default used.
TEST(SimConfig, UnknownRigKeyNamesTheKey) {
  EXPECT_TRUE(Names(errorOf({"rig.camera_fsp=750"}), "rig.camera_fsp"));
  EXPECT_TRUE(Names(errorOf({"rig.typo=1"}), "rig.typo"));
}

// Bug (found by tests/fuzz, fuzz.config): a rig section, rig.plane or
// rig.camera that is not a map made the shorthands throw yaml-cpp's
// InvalidNode ("operator[] call on a scalar"), which names no file.
TEST(SimConfig, RigSectionsThatAreNotMaps) {
  const std::string f(kFile);
  EXPECT_EQ(errorOf({}, "rig: 5\n"), f + ": rig: expected a map");
  EXPECT_EQ(errorOf({}, "rig: [1, 2]\n"), f + ": rig: expected a map");
  EXPECT_EQ(errorOf({"rig.motion=shake"}, "rig:\n  plane: 3\n"), f + ": rig.plane: expected a map");
  EXPECT_EQ(errorOf({"rig.texture=a.png"}, "rig:\n  plane: [1]\n"), f + ": rig.plane: expected a map");
  EXPECT_EQ(errorOf({"rig.camera_motion=shake"}, "rig:\n  camera: x\n"), f + ": rig.camera: expected a map");
}

}  // namespace
}  // namespace stickies::rig_sim

// ---- rig.outage ---------------------------------------------------------

namespace stickies::rig_sim {
namespace {

TEST(SimConfig, OutageOffByDefault) { EXPECT_FALSE(parse({}).outage.enabled()); }

TEST(SimConfig, OutageKeys) {
  const SimConfig s = parse({"rig.outage.service=fiducial_tracker", "rig.outage.at_frame=400", "rig.outage.frames=16"});
  EXPECT_EQ(s.outage.service, "fiducial_tracker");
  EXPECT_EQ(s.outage.at_frame, 400);
  EXPECT_EQ(s.outage.frames, 16);
}

TEST(SimConfig, OutageErrorsNameTheKey) {
  const std::vector<std::string> ok = {"rig.outage.at_frame=400", "rig.outage.frames=8"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.end(), ok.begin(), ok.end());
    return more;
  };
  EXPECT_NE(errorOf(with({"rig.outage.service=rig_sim"})).find("configs/loop-test.yaml: rig.outage.service: 'rig_sim' is not a pipeline service"),
            std::string::npos);
  EXPECT_NE(errorOf({"rig.outage.service=controller", "rig.outage.at_frame=0", "rig.outage.frames=8"})
                .find("rig.outage.at_frame: must be >= 1"),
            std::string::npos);
  EXPECT_NE(errorOf({"rig.outage.service=controller", "rig.outage.at_frame=5", "rig.outage.frames=0"})
                .find("rig.outage.frames: must be >= 1"),
            std::string::npos);
  EXPECT_NE(errorOf(with({"rig.outage.service=controller", "rig.outage.typo=1"})).find("rig.outage.typo: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf(with({"rig.outage.service=controller", "rig.clock=realtime"})).find("rig.outage: lock-step only"),
            std::string::npos);
  EXPECT_NE(errorOf({"rig.outage.service=controller"}).find("rig.outage.at_frame"), std::string::npos)
      << "at_frame and frames are required";
}

}  // namespace
}  // namespace stickies::rig_sim

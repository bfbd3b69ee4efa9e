// --config A --config B: B merged over A, and a bad value still names the
// file (and key) that wrote it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

#include "error_of.h"
#include "util/config.h"

namespace stickies {
namespace {

namespace fs = std::filesystem;

std::string errorOf(const std::function<void()>& f) { return test::errorOf<ConfigError>(f); }

class ConfigLayers : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("stickies-config-layers-" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "over");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(ConfigLayers, LaterFilesOverrideMapsMergeListsReplace) {
  const std::string a = write("a.yaml",
                              "camera: {width: 640, fps: 400}\n"
                              "services: [{name: x}, {name: y}]\n"
                              "run: {duration_s: 2}\n");
  const std::string b = write("b.yaml", "camera: {fps: 60}\nservices: [{name: z}]\nextra: {k: 1}\n");
  Config c = Config::load({a, b});
  EXPECT_EQ(c.get<int>("camera.width"), 640);  // kept from a
  EXPECT_EQ(c.get<int>("camera.fps"), 60);     // b wins
  ASSERT_EQ(c.list("services").size(), 1u);    // a list is replaced, not appended
  EXPECT_EQ(c.list("services")[0].get<std::string>("name"), "z");
  EXPECT_EQ(c.get<int>("extra.k"), 1);
  EXPECT_EQ(c.get<double>("run.duration_s"), 2.0);
  c.applyOverride("camera.fps=30");  // --set goes on top of every layer
  EXPECT_EQ(c.get<int>("camera.fps"), 30);
  // Three layers: the last wins.
  const std::string d = write("d.yaml", "camera: {fps: 10}\n");
  EXPECT_EQ(Config::load({a, b, d}).get<int>("camera.fps"), 10);
  // One file is exactly Config::load(path).
  EXPECT_EQ(YAML::Dump(Config::load({a}).node()), YAML::Dump(Config::load(a).node()));
}

TEST_F(ConfigLayers, ErrorsNameTheFileThatSetTheValue) {
  const std::string a = write("a.yaml", "camera: {width: abc, fps: 400}\nservices: [{name: x}]\n");
  const std::string b = write("over/b.yaml", "camera: {fps: fast}\nservices: [{name: z, period: slow}]\n");
  const Config c = Config::load({a, b});
  EXPECT_EQ(errorOf([&] { c.get<int>("camera.fps"); }), b + ": camera.fps: expected an integer, got 'fast'");
  EXPECT_EQ(errorOf([&] { c.section("camera").get<int>("width"); }),
            a + ": camera.width: expected an integer, got 'abc'");
  EXPECT_EQ(errorOf([&] { c.list("services")[0].get<double>("period"); }),
            b + ": services[0].period: expected a number, got 'slow'");
  EXPECT_EQ(errorOf([&] { c.section("camera").rejectUnknown({"width"}); }).rfind(b + ": camera.fps: unknown key", 0), 0u);
  // Nobody set a missing key: the first file is named.
  EXPECT_EQ(errorOf([&] { c.get<int>("camera.height"); }), a + ": camera.height: missing");
  // What a layer wrote, for relative paths in it.
  EXPECT_EQ(c.fileOf("camera.fps"), b);
  EXPECT_EQ(c.section("camera").fileOf("width"), a);
  // A --set over a layer's key is no longer that layer's: --set names the first file.
  Config s = Config::load({a, b});
  s.applyOverride("camera.fps=x");
  EXPECT_EQ(errorOf([&] { s.get<int>("camera.fps"); }), a + ": camera.fps: expected an integer, got 'x'");
  EXPECT_EQ(s.fileOf("camera.width"), a);
}

TEST_F(ConfigLayers, ALaterMapReplacingAValueOwnsItsWholeSubtree) {
  const std::string a = write("a.yaml", "rig: {plane: 3}\n");
  const std::string b = write("b.yaml", "rig: {plane: {texture: t.png, width_mm: wide}}\n");
  const Config c = Config::load({a, b});
  EXPECT_EQ(c.section("rig").section("plane").fileOf("texture"), b);
  EXPECT_EQ(errorOf([&] { c.get<double>("rig.plane.width_mm"); }).rfind(b + ": rig.plane.width_mm", 0), 0u);
}

TEST_F(ConfigLayers, RunInstanceAppliesOnceToTheMergedResult) {
  const std::string a = write("a.yaml", "lcm: {url: 'udpm://239.255.76.67:7667?ttl=0'}\n");
  const std::string b = write("b.yaml", "run: {instance: 2}\n");
  const Config c = Config::load({a, b});
  EXPECT_NE(c.get<std::string>("lcm.url").find(":7671"), std::string::npos) << c.get<std::string>("lcm.url");
}

TEST_F(ConfigLayers, BadLayersAreNamed) {
  const std::string a = write("a.yaml", "x: 1\n");
  const std::string bad = write("bad.yaml", "x: [1, 2\n");
  const std::string list = write("list.yaml", "- 1\n");
  const std::string complex = write("complex.yaml", "? [a]\n: 1\n");
  EXPECT_EQ(errorOf([&] { Config::load({a, bad}); }).rfind(bad + ": line", 0), 0u);
  EXPECT_EQ(errorOf([&] { Config::load({a, list}); }).rfind(list + ": the top level", 0), 0u);
  EXPECT_EQ(errorOf([&] { Config::load({a, complex}); }).rfind(complex + ": a key must be a plain name", 0), 0u);
  const std::string none = (dir_ / "none.yaml").string();
  EXPECT_EQ(errorOf([&] { Config::load({a, none}); }), none + ": cannot open the file");
  EXPECT_NE(errorOf([] { Config::load(std::vector<std::string>{}); }), "");
}

}  // namespace
}  // namespace stickies

// Bad configuration says which file and which key.
#include <gtest/gtest.h>

#include "error_of.h"
#include "util/config.h"

using stickies::Config;
using stickies::ConfigError;

namespace {
std::string errorOf(const std::function<void()>& f) { return stickies::test::errorOf<ConfigError>(f); }
// Bug (found by tests/fuzz, fuzz.config, after 843754 mutations): a complex
// key made keys() (every parser's unknown-key check) throw yaml-cpp's
// BadConversion, which names no file.
TEST(Config, ComplexKeyIsAnErrorNamingTheFile) {
  try {
    Config::parse("? [a, b]\n: 1\n", "k.yaml").keys();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("k.yaml: a key must be a plain name", 0), 0u) << e.what();
  }
  try {
    Config::parse("rig:\n  ? [a]\n  : 1\n", "k.yaml").section("rig").keys();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("k.yaml: rig: a key must be a plain name", 0), 0u) << e.what();
  }
}

}  // namespace

TEST(Config, TypedAccessAndOverrides) {
  Config c = Config::parse("camera:\n  width: 640\n  focal_px: 730.5\n  name: cam0\n  k: [1, 2.5]\n", "rig.yaml");
  EXPECT_EQ(c.section("camera").get<int>("width"), 640);
  EXPECT_DOUBLE_EQ(c.get<double>("camera.focal_px"), 730.5);
  EXPECT_EQ(c.get<std::string>("camera.name"), "cam0");
  EXPECT_EQ(c.get<std::vector<double>>("camera.k").size(), 2u);
  EXPECT_EQ(c.get<int>("camera.height", 480), 480);
  c.applyOverride("camera.width=320");
  c.applyOverride("projector.width=1024");
  EXPECT_EQ(c.get<int>("camera.width"), 320);
  EXPECT_EQ(c.get<int>("projector.width"), 1024);
}

TEST(Config, ErrorsNameFileAndKey) {
  const Config c = Config::parse("camera:\n  width: abc\n  fps: .nan\n", "rig.yaml");
  EXPECT_EQ(errorOf([&] { c.get<int>("camera.width"); }), "rig.yaml: camera.width: expected an integer, got 'abc'");
  EXPECT_EQ(errorOf([&] { c.section("camera").get<double>("focal_px"); }), "rig.yaml: camera.focal_px: missing");
  EXPECT_NE(errorOf([&] { c.get<double>("camera.fps"); }).find("rig.yaml: camera.fps: expected a finite number"),
            std::string::npos);
  EXPECT_NE(errorOf([] { Config::load("/nonexistent/x.yaml"); }).find("/nonexistent/x.yaml: cannot open"),
            std::string::npos);
  EXPECT_NE(errorOf([] { Config::parse("a: [1, 2\n", "bad.yaml"); }).find("bad.yaml: line"), std::string::npos);
  EXPECT_NE(errorOf([] { Config::parse("- 1\n- 2\n", "list.yaml"); }).find("list.yaml: the top level"),
            std::string::npos);
  Config d = Config::parse("a: 1\n", "o.yaml");
  EXPECT_NE(errorOf([&] { d.applyOverride("novalue"); }).find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(errorOf([&] { d.applyOverride("a.b=2"); }).find("not a map"), std::string::npos);
}

namespace stickies {
namespace {

TEST(Config, RejectUnknownNamesTheFileTheKeyAndWhatIsKnown) {
  const Config c = Config::parse("sec:\n  alpha: 1\n  gamma: 2\n", "r.yaml");
  EXPECT_NO_THROW(c.sectionOr("sec").rejectUnknown({"alpha", "gamma", "delta"}));
  EXPECT_NO_THROW(c.sectionOr("missing").rejectUnknown({}));
  try {
    c.sectionOr("sec").rejectUnknown({"alpha", "beta"}, ", or the shorthand g");
    FAIL() << "gamma accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "r.yaml: sec.gamma: unknown key (expected one of: alpha, beta, or the shorthand g)");
  }
}

}  // namespace
}  // namespace stickies

// The checks of the Aravis backend without a camera (found by tests/fuzz):
// a buffer of the wrong size, format or padding (aravis_frame_check.h) and
// the capture.aravis config; the latency stages from a frame's stamps
// (aravis_latency.h).
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <cstdint>

#include "aravis_config.h"
#include "aravis_frame_check.h"
#include "aravis_latency.h"
#include "util/config.h"

namespace stickies {
namespace {

// Bug: the Aravis backend computed the stride as width + pad_x in int and
// the needed size as size_t(stride) * (height - 1) + width: a negative
// padding of -(width + 1) made the stride -1, the product wrap, and a buffer
// of a few bytes pass; the frame was then read with a stride of -1.
TEST(CameraBufferCheck, CameraBufferNegativePaddingIsRefused) {
  using namespace capture;
  constexpr uint32_t kMono8 = 0x01080001;
  BufferFacts b{kMono8, 640, 480, -641, 0, true, 640};
  const int old_stride = b.width + b.pad_x;
  const bool old_ok = b.size >= static_cast<size_t>(old_stride) * static_cast<size_t>(b.height - 1) +
                                    static_cast<size_t>(b.width);
  EXPECT_TRUE(old_ok);  // what the old check said
  EXPECT_FALSE(checkMono8Buffer(b, kMono8, 640, 480).ok);
  b.pad_x = INT_MAX;  // width + pad_x overflowed int
  b.size = SIZE_MAX;
  EXPECT_FALSE(checkMono8Buffer(b, kMono8, 640, 480).ok);
}

TEST(CameraBufferCheck, CameraBufferExactFitAcceptedOneByteShortRefused) {
  using namespace capture;
  constexpr uint32_t kMono8 = 0x01080001;
  BufferFacts b{kMono8, 640, 480, 8, 0, true, size_t{648} * 479 + 640};
  const BufferCheck r = checkMono8Buffer(b, kMono8, 640, 480);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.stride, 648);
  b.size -= 1;
  EXPECT_FALSE(checkMono8Buffer(b, kMono8, 640, 480).ok);
  b.size += 1;
  b.pixel_format = 0x01100003;  // Mono12
  EXPECT_FALSE(checkMono8Buffer(b, kMono8, 640, 480).ok);
  b.pixel_format = kMono8;
  b.height = 479;
  EXPECT_FALSE(checkMono8Buffer(b, kMono8, 640, 480).ok);
}

// Bug: a feature name that is not a string (a YAML complex key) threw
// yaml-cpp's BadConversion, which names no file (fuzz.config).
TEST(CameraConfig, FeatureNameMustBeAString) {
  const Config c = Config::parse("capture:\n  aravis:\n    features:\n      ? [a, b]\n      : 1\n", "cam.yaml");
  try {
    capture::parseAravisConfig(c.section("capture"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cam.yaml: capture.aravis.features", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace stickies

namespace stickies::capture {
namespace {

// The latency stages of one frame from its stamps; a done stamp that is not
// known is taken as the pop (no wake time), a missing device stamp leaves
// the camera stage unknown.
TEST(AravisLatency, StagesFromStamps) {
  FrameStamps s;
  s.device_utime = 1000;
  s.first_utime = 1400;
  s.done_utime = 3900;
  s.popped_utime = 3950;
  s.mapped_utime = 4000;
  s.published_utime = 4120;
  auto d = stageDurations(s);
  EXPECT_DOUBLE_EQ(d[static_cast<size_t>(LatencyStage::kCamera)], 400);
  EXPECT_DOUBLE_EQ(d[static_cast<size_t>(LatencyStage::kTransfer)], 2500);
  EXPECT_DOUBLE_EQ(d[static_cast<size_t>(LatencyStage::kWake)], 50);
  EXPECT_DOUBLE_EQ(d[static_cast<size_t>(LatencyStage::kMap)], 50);
  EXPECT_DOUBLE_EQ(d[static_cast<size_t>(LatencyStage::kPublish)], 120);
  EXPECT_DOUBLE_EQ(d[static_cast<size_t>(LatencyStage::kOurs)], 220);
  s.done_utime = 0;
  s.device_utime = 0;
  d = stageDurations(s);
  EXPECT_TRUE(std::isnan(d[static_cast<size_t>(LatencyStage::kCamera)]));
  EXPECT_DOUBLE_EQ(d[static_cast<size_t>(LatencyStage::kTransfer)], 2550);
  EXPECT_DOUBLE_EQ(d[static_cast<size_t>(LatencyStage::kWake)], 0);
  EXPECT_DOUBLE_EQ(d[static_cast<size_t>(LatencyStage::kOurs)], 170);
  LatencyStages stages;
  for (int i = 0; i < 5; ++i) {
    s.published_utime = 4000 + 100 * i;
    stages.record(s);
  }
  EXPECT_EQ(stages.frames(), 5u);
  EXPECT_DOUBLE_EQ(stages.percentileUs(LatencyStage::kPublish, 0.5), 200);
  EXPECT_TRUE(std::isnan(stages.percentileUs(LatencyStage::kCamera, 0.5)));
  EXPECT_NE(stages.summary().find("ours p50/p99"), std::string::npos);
}

}  // namespace
}  // namespace stickies::capture

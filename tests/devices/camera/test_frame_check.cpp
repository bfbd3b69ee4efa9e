// The checks of the Aravis backend without a camera (found by tests/fuzz):
// a buffer of the wrong size, format or padding (aravis_frame_check.h) and
// the capture.aravis config.
#include <gtest/gtest.h>

#include <climits>
#include <cstdint>

#include "aravis_config.h"
#include "aravis_frame_check.h"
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

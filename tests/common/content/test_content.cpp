// common/content: the binary frame sequence, the content sources, the
// annotation anchors and the colour observer picture.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "content/animation_source.h"
#include "content/annotation_overlay.h"
#include "content/audio_spectrum_source.h"
#include "content/bitplane_sequence.h"
#include "content/content_config.h"
#include "content/image_source.h"
#include "content/observer_picture.h"
#include "content/video_file_source.h"
#include "display/projector_picture.h"
#include "geometry/homography.h"
#include "rig/patterns.h"
#include "rig/renderer.h"
#include "rig/rig_config.h"
#include "rig/scene.h"

namespace fs = std::filesystem;
using namespace stickies;
using namespace stickies::content;

namespace {

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("stk_ct_content_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

cv::Mat randomBgr(cv::Size s, unsigned seed) {
  cv::Mat m(s, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

void writeWavSine(const fs::path& p, int rate, double hz, double seconds, double amplitude) {
  const int n = static_cast<int>(rate * seconds);
  std::ofstream o(p, std::ios::binary);
  auto u32 = [&](uint32_t v) { o.write(reinterpret_cast<const char*>(&v), 4); };
  auto u16 = [&](uint16_t v) { o.write(reinterpret_cast<const char*>(&v), 2); };
  o.write("RIFF", 4);
  u32(36 + 2 * n);
  o.write("WAVEfmt ", 8);
  u32(16);
  u16(1);
  u16(1);
  u32(rate);
  u32(2 * rate);
  u16(2);
  u16(16);
  o.write("data", 4);
  u32(2 * n);
  for (int i = 0; i < n; ++i) u16(static_cast<uint16_t>(static_cast<int16_t>(std::lround(
                                 amplitude * 32767 * std::sin(2 * M_PI * hz * i / rate)))));
}

}  // namespace

TEST(BitplaneSequence, BitplanesReconstructThe24BitValues) {
  const cv::Mat img = randomBgr({37, 23}, 1);
  cv::Mat sum(img.size(), CV_32SC3, cv::Scalar::all(0)), plane;
  for (int c = 0; c < 3; ++c)
    for (int b = 0; b < 8; ++b) {
      bitplane(img, c, b, plane);
      for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x)
          if (plane.at<uint8_t>(y, x)) sum.at<cv::Vec3i>(y, x)[c] += 1 << b;
    }
  cv::Mat back;
  sum.convertTo(back, CV_8UC3);
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);
}

TEST(BitplaneSequence, Paper4IsFourBitColourWithAFiducialEverySixthFrame) {
  const BitplaneSequence q = BitplaneSequence::named("paper4");
  EXPECT_EQ(q.size(), 36);
  EXPECT_EQ(q.fiducialSlots(), 6);
  EXPECT_TRUE(q.fiducialEvery(6));
  EXPECT_FALSE(q.fiducialEvery(4));
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(q.levels(c), 16) << "channel " << c;
    // Bit 7 twice at light 1, bit 6 once, bit 5 at 0.5, bit 4 at 0.25; twice per period of 36.
    EXPECT_NEAR(q.peakLight(c), 2 * (2 + 1 + 0.5 + 0.25) / 36.0, 1e-12);
    for (int v = 1; v < 256; ++v) EXPECT_GE(q.channelLight(c, v), q.channelLight(c, v - 1));
    // Only the top 4 bits count; values are binary-weighted: 0x10 is 1/15 of 0xF0.
    EXPECT_DOUBLE_EQ(q.channelLight(c, 0x0F), 0.0);
    EXPECT_NEAR(q.channelLight(c, 0x10) * 15, q.channelLight(c, 0xF0), 1e-12);
  }
  const BitplaneSequence b = BitplaneSequence::named("bitplanes24");
  EXPECT_TRUE(b.fiducialEvery(6));
  EXPECT_EQ(b.fiducialSlots() % 2, 0);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(b.levels(c), 256);
  // The brightness loss of 8 bits: the LSB frames are dim, so less light than paper4 at full scale.
  EXPECT_LT(b.peakLight(2), q.peakLight(2));
}

TEST(BitplaneSequence, TimeAverageOfTheBinaryFramesIsTheLut) {
  const BitplaneSequence q = BitplaneSequence::named("paper4");
  const cv::Mat img = randomBgr({19, 13}, 2);
  const cv::Mat dark(img.size(), CV_8UC1, cv::Scalar(0));
  cv::Mat acc(img.size(), CV_32FC3, cv::Scalar::all(0)), f;
  for (int i = 0; i < q.size(); ++i) {
    q.binaryFrame(i, img, dark, dark, i, f);
    acc += f;
  }
  acc /= q.size();
  double worst = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(acc.at<cv::Vec3f>(y, x)[c] - q.channelLight(c, img.at<cv::Vec3b>(y, x)[c])));
  EXPECT_LT(worst, 1e-6);
}

TEST(BitplaneSequence, FiducialFramesAverageToAUniformLevelOverOnePeriod) {
  const cv::Size proj(240, 180);
  const Quad quad = rectQuad(60.5, 40.5, 110, 100);
  cv::Mat f, nf;
  rig::makeFiducial(f, proj, quad, Polarity::kF, FiducialLayout{});
  rig::makeFiducial(nf, proj, quad, Polarity::kNotF, FiducialLayout{});
  const cv::Mat area = (f > 0) | (nf > 0);
  ASSERT_GT(cv::countNonZero(area), 5000);
  ASSERT_GT(cv::countNonZero(f > 0), 1000);  // a real pattern: F alone is not uniform
  const cv::Mat black(proj, CV_8UC3, cv::Scalar::all(0));
  auto average = [&](const BitplaneSequence& q, long first_fiducial) {
    cv::Mat acc(proj, CV_32FC3, cv::Scalar::all(0)), b;
    long k = first_fiducial;
    for (int i = 0; i < q.size(); ++i) {
      const bool fid = q.slots()[static_cast<size_t>(i)].kind == BinarySlot::Kind::kFiducial;
      q.binaryFrame(i, black, f, nf, fid ? k : 0, b);
      if (fid) ++k;
      acc += b;
    }
    return cv::Mat(acc / q.size());
  };
  for (long first : {0L, 1L}) {  // a video frame may start at F or at ~F
    const BitplaneSequence q = BitplaneSequence::named("paper4");
    cv::Mat avg = average(q, first), ch;
    cv::extractChannel(avg, ch, 1);
    cv::Scalar mean, sd;
    cv::meanStdDev(ch, mean, sd, area);
    EXPECT_LT(sd[0], 1e-6) << "F/~F flicker left in the time average (first fiducial " << first << ")";
    EXPECT_NEAR(mean[0], 3.0 / 36.0, 1e-6);  // 6 fiducial slots, each pixel lit in half of them
    EXPECT_NEAR(q.fiducialAverage(true, false, first), 3.0 / 36.0, 1e-12);
  }
  // An odd number of fiducial slots does not average out: the test can fail.
  const BitplaneSequence odd = BitplaneSequence::parse({"R7", "F", "G7", "F", "B7", "F"});
  cv::Mat avg = average(odd, 0), ch;
  cv::extractChannel(avg, ch, 0);
  cv::Scalar mean, sd;
  cv::meanStdDev(ch, mean, sd, area);
  EXPECT_GT(sd[0], 0.05);
}

TEST(BitplaneSequence, BadTokensNameTheTokenAndItsIndex) {
  try {
    BitplaneSequence::parse({"R7", "R8"});
    FAIL() << "R8 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("token 1 'R8'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BitplaneSequence::parse({"G3@1.5"}), std::invalid_argument);
  EXPECT_THROW(BitplaneSequence::parse({}), std::invalid_argument);
  EXPECT_THROW(BitplaneSequence::named("paper5"), std::invalid_argument);
}

TEST(ContentSources, VideoFileLoopsAndKeepsItsSize) {
  const fs::path p = tempDir() / "loop.avi";
  {
    cv::VideoWriter vw(p.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(64, 48), true);
    ASSERT_TRUE(vw.isOpened());
    for (int i = 0; i < 5; ++i) vw.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 50, 0, 255 - i * 50)));
  }
  VideoFileSource v(p.string(), cv::Size(32, 32));
  EXPECT_EQ(v.frameCount(), 5);
  EXPECT_NEAR(v.fps(), 10.0, 1e-6);
  EXPECT_EQ(v.size(), cv::Size(32, 32));
  EXPECT_EQ(v.frameAt(0.31).size(), cv::Size(32, 32));
  EXPECT_EQ(v.indexAt(0.31), 3);
  EXPECT_EQ(v.indexAt(0.31 + 0.5), 3);  // 5 frames at 10 fps: a 0.5 s loop
  EXPECT_EQ(v.indexAt(0.49), 4);
  EXPECT_EQ(v.indexAt(0.51), 0);
  const double b3 = v.frameAt(0.35).at<cv::Vec3b>(16, 16)[0];
  EXPECT_NEAR(b3, 150, 12);  // MJPG is lossy
  EXPECT_NEAR(v.frameAt(0.85).at<cv::Vec3b>(16, 16)[0], b3, 1e-9);
}

TEST(ContentSources, UnreadableFilesNameTheFileAndTheKey) {
  const Config c = Config::parse("projector:\n  content:\n    source: video\n    video: /nonexistent/clip.avi\n",
                                 "app.yaml");
  const Config sec = c.section("projector").section("content");
  const ContentSpec spec = parseContentSpec(sec);
  try {
    openContent(spec, sec);
    FAIL() << "a missing video was accepted";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("app.yaml: projector.content.video"), std::string::npos) << w;
    EXPECT_NE(w.find("/nonexistent/clip.avi"), std::string::npos) << w;
  }
  const Config a = Config::parse("content:\n  source: audio_spectrum\n  audio: /nonexistent/a.wav\n", "g.yaml");
  try {
    openContent(parseContentSpec(a.section("content")), a.section("content"));
    FAIL() << "a missing wav was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("g.yaml: content.audio"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/nonexistent/a.wav"), std::string::npos) << e.what();
  }
  const Config bad = Config::parse("content:\n  sequence: [R7, X1]\n  colr: 1\n", "b.yaml");
  EXPECT_THROW(parseContentSpec(bad.section("content")), ConfigError);
  const Config seq = Config::parse("content:\n  sequence: [R7, X1]\n", "b.yaml");
  try {
    parseContentSpec(seq.section("content"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("b.yaml: content.sequence"), std::string::npos) << e.what();
  }
  const Config four = Config::parse("content:\n  sequence: paper4\n", "s.yaml");
  const ContentSpec s4 = parseContentSpec(four.section("content"));
  EXPECT_NO_THROW(sequenceOf(s4, four.section("content"), 6));
  EXPECT_THROW(sequenceOf(s4, four.section("content"), 4), ConfigError);  // rig.binary_per_camera 4
}

TEST(ContentSources, AnimationAndImageAreDeterministicInTime) {
  AnimationSource a(cv::Size(96, 80), 2.0);
  const cv::Mat t0 = a.frameAt(0.25).clone();
  EXPECT_EQ(t0.size(), cv::Size(96, 80));
  EXPECT_EQ(t0.type(), CV_8UC3);
  const cv::Mat t1 = a.frameAt(0.75).clone();
  EXPECT_GT(cv::norm(t0, t1, cv::NORM_L1), 1000.0);  // it moves
  EXPECT_EQ(cv::norm(a.frameAt(0.25), t0, cv::NORM_INF), 0.0);  // same t, same picture
  ImageSource card("", cv::Size(64, 64));
  EXPECT_EQ(card.frameAt(3.0).size(), cv::Size(64, 64));
  EXPECT_THROW(ImageSource("/nonexistent/x.png", cv::Size(8, 8)), std::runtime_error);
}

TEST(ContentSources, AudioSpectrumPeaksAtTheToneAndLoops) {
  const fs::path p = tempDir() / "a440.wav";
  writeWavSine(p, 22050, 440.0, 1.0, 0.5);
  AudioSpectrumSource s(p.string(), cv::Size(128, 64));
  s.frameAt(0.5);
  const std::vector<float> lv = s.levels();
  const int peak = static_cast<int>(std::max_element(lv.begin(), lv.end()) - lv.begin());
  EXPECT_NEAR(s.bandCentreHz(peak), 440.0, 440.0 * 0.15) << "band " << peak;
  EXPECT_GT(lv[static_cast<size_t>(peak)], 0.8f);  // -6 dB of full scale on a -60 dB floor
  EXPECT_LT(lv.front(), 0.5f);
  const cv::Mat a = s.frameAt(0.3).clone();
  EXPECT_EQ(cv::norm(s.frameAt(1.3), a, cv::NORM_INF), 0.0);  // a 1 s file loops
  const fs::path junk = tempDir() / "junk.wav";
  std::ofstream(junk) << "not a wav";
  try {
    AudioSpectrumSource bad(junk.string(), cv::Size(64, 64));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(junk.string()), std::string::npos) << e.what();
  }
}

// An anchor given in texture px is drawn where that texel is seen: render
// the projector's disc onto the tilted sheet and find it in the camera.
TEST(AnnotationOverlay, AnchorLandsOnItsTexelInTheRenderedView) {
  const fs::path tex = tempDir() / "white.png";
  cv::imwrite(tex.string(), cv::Mat(400, 500, CV_8UC1, cv::Scalar(255)));
  rig::RigConfig rc;
  rc.texture_path = tex.string();
  rc.plane_motion = rig::Trajectory::spin(4.0, 30.0);
  rc.render.noise = false;
  rc.render.blur_sigma_px = 0.0;
  const rig::Scene scene = rig::buildScene(rc);
  const rig::FrameGeometry g = scene.at(1.0 / 16.0);  // 30 deg about the vertical axis
  const Quad rect = rectQuad(351.5, 223.5, 320, 320);
  const auto cam = rig::projectorToCamera(g, rect);
  ASSERT_TRUE(cam);
  Quad texels;
  for (int i = 0; i < 4; ++i) texels[i] = applyH(g.homographies.cam_to_texel, (*cam)[i]);
  const auto content_h = homographyFrom4(rectQuad(0, 0, 1, 1), rect);
  ASSERT_TRUE(content_h);
  const cv::Size proj(1024, 768);
  rig::Renderer renderer(scene, rc.render);
  cv::Mat base, lit;
  const cv::Mat black(proj, CV_8UC1, cv::Scalar(0));
  renderer.render(g, black, 0, base);
  double worst = 0;
  for (const Vec2& frac : {Vec2(0.3, 0.4), Vec2(0.8, 0.2), Vec2(1.15, 0.6)}) {  // the last outside the content
    // The texel at that fraction of the content quad (bilinear in texel space is enough for a target).
    const Vec2 top = texels[0] + frac.x() * (texels[1] - texels[0]);
    const Vec2 bottom = texels[3] + frac.x() * (texels[2] - texels[3]);
    const Vec2 target = top + frac.y() * (bottom - top);
    AnnotationOverlay ov({Anchor{"", target, cv::Scalar(255, 255, 255)}}, 6.0);
    std::array<cv::Mat, 3> planes;
    for (cv::Mat& p : planes) p = cv::Mat(proj, CV_8UC1, cv::Scalar(0));
    ASSERT_EQ(ov.draw(texels, *content_h, 1.0, planes), 1);
    renderer.render(g, planes[1], 0, lit);
    cv::Mat diff;
    cv::subtract(lit, base, diff, cv::noArray(), CV_32F);
    const cv::Moments m = cv::moments(diff);
    ASSERT_GT(m.m00, 100.0);
    const Vec2 seen(m.m10 / m.m00, m.m01 / m.m00);
    const Vec2 truth = applyH(g.homographies.cam_to_texel.inverse(), target);
    worst = std::max(worst, (seen - truth).norm());
    EXPECT_LT((seen - truth).norm(), 0.5) << "anchor at " << frac.transpose();
  }
  std::cout << "worst anchor error " << worst << " camera px\n";
}

TEST(ObserverPicture, ContentLightAndTheFiducialVeil) {
  const cv::Size proj(320, 240);
  const BitplaneSequence q = BitplaneSequence::named("paper4");
  ObserverPicture pic(proj, q, FiducialLayout{}, ContrastSettings{1.0, 0.5});
  const cv::Mat white(64, 64, CV_8UC3, cv::Scalar::all(255));
  const Quad rect = rectQuad(100.5, 60.5, 120, 120);
  const auto h = homographyFrom4(rectQuad(0, 0, 1, 1), rect);
  ASSERT_TRUE(h);
  const auto& planes = pic.track(white, *h, rect);
  const double content = 255.0 * q.peakLight(2);
  const double veil = 255.0 * 0.5 * q.fiducialAverage(true, false);
  EXPECT_NEAR(planes[2].at<uint8_t>(120, 160), content + veil, 1.5);
  EXPECT_NEAR(planes[2].at<uint8_t>(10, 10), 0, 0.5);  // outside content and fiducial
}

// The window backend shows a moving source by replacing the picture's content.
TEST(ContentSources, PictureRendererTakesANewContentFrame) {
  const cv::Size proj(200, 150);
  display::PictureRenderer pic(proj, cv::Mat(32, 32, CV_8UC1, cv::Scalar(40)));
  rig::ShownState s;
  s.mode = rig::ProjectorMode::kTrack;
  const auto h = homographyFrom4(rectQuad(0, 0, 1, 1), rectQuad(50.5, 40.5, 100, 70));
  ASSERT_TRUE(h);
  s.content_h = *h;
  EXPECT_EQ(pic.draw(rig::PatternKind::kContent, s).at<uint8_t>(75, 100), 40);
  AnimationSource anim(cv::Size(32, 32));
  cv::Mat grey;
  cv::cvtColor(anim.frameAt(0.5), grey, cv::COLOR_BGR2GRAY);
  grey.setTo(cv::Scalar(200));
  pic.setContent(grey);
  EXPECT_EQ(pic.draw(rig::PatternKind::kContent, s).at<uint8_t>(75, 100), 200);
  EXPECT_THROW(pic.setContent(anim.frameAt(0.5)), std::invalid_argument);  // BGR: convert first
}

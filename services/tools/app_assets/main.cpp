// stickies-app-assets: makes the files the applications (configs/apps,
// scripts/app) need at run time, so that no large binary is committed:
//
//   stickies-app-assets video OUT.avi [--duration-s S] [--fps F] [--size PX]
//       a colour video (MJPG, which every OpenCV build writes) of the
//       generated animation with a frame counter: the "video on paper".
//   stickies-app-assets guitar IN.png OUT.png [--outside R]
//       the print IN cut to a guitar's outline (body, waist, neck, sound
//       hole; a landscape print is turned upright first); outside it the
//       reflectance is scaled by R (a dark stand):
//       a non-rectangular textured surface for the audio visualiser.
//   stickies-app-assets frame OUT.png [--size PX]
//       black content with a thin border: the map app's content, so that
//       only the annotations and the content's edge are lit.
//   stickies-app-assets frames VIDEO OUT_PREFIX [--every N]
//       every N-th frame of a video as OUT_PREFIX_<index>.png (to look at
//       an observer video; no ffmpeg needed).
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "content/animation_source.h"
#include "stickies_version.h"

namespace {

int makeVideo(const std::string& out, double seconds, double fps, int size) {
  cv::VideoWriter vw(out, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(size, size), true);
  if (!vw.isOpened()) {
    std::cerr << "stickies-app-assets: cannot write video '" << out << "' (MJPG)\n";
    return 1;
  }
  stickies::content::AnimationSource anim(cv::Size(size, size), 3.0);
  const int n = static_cast<int>(seconds * fps);
  for (int i = 0; i < n; ++i) {
    cv::Mat f = anim.frameAt(i / fps).clone();
    // Moving colour bars along the top: a video, not only the animation.
    const int bars = 7, bw = size / bars;
    for (int b = 0; b < bars; ++b) {
      const int x = (b * bw + i * 3) % size;
      const cv::Scalar c((b & 1) * 255, (b & 2) * 127, (b & 4) * 63);
      cv::rectangle(f, {x, size / 40}, {std::min(size - 1, x + bw / 2), size / 8}, c, cv::FILLED);
    }
    char label[32];
    std::snprintf(label, sizeof label, "#%03d", i);
    cv::putText(f, label, {size / 2, size - size / 12}, cv::FONT_HERSHEY_SIMPLEX, size / 300.0,
                cv::Scalar(255, 255, 255), std::max(1, size / 128), cv::LINE_AA);
    vw.write(f);
  }
  std::cout << out << ": " << n << " frames " << size << "x" << size << " at " << fps << " fps\n";
  return 0;
}

int makeGuitar(const std::string& in, const std::string& out, double outside) {
  cv::Mat tex = cv::imread(in, cv::IMREAD_COLOR);
  if (tex.empty()) {
    std::cerr << "stickies-app-assets: cannot read texture '" << in << "'\n";
    return 1;
  }
  if (tex.cols > tex.rows) cv::rotate(tex, tex, cv::ROTATE_90_CLOCKWISE);  // a guitar stands upright
  const int w = tex.cols, h = tex.rows;
  auto P = [&](double x, double y) { return cv::Point(static_cast<int>(x * w), static_cast<int>(y * h)); };
  auto S = [&](double rx, double ry) { return cv::Size(static_cast<int>(rx * w), static_cast<int>(ry * h)); };
  cv::Mat mask(tex.size(), CV_8UC1, cv::Scalar(0));
  // Portrait guitar on the sheet: neck up, lower bout at the bottom.
  cv::ellipse(mask, P(0.5, 0.66), S(0.34, 0.31), 0, 0, 360, cv::Scalar(255), cv::FILLED, cv::LINE_AA);
  cv::ellipse(mask, P(0.5, 0.36), S(0.27, 0.24), 0, 0, 360, cv::Scalar(255), cv::FILLED, cv::LINE_AA);
  cv::rectangle(mask, P(0.455, 0.0), P(0.545, 0.2), cv::Scalar(255), cv::FILLED);
  cv::circle(mask, P(0.5, 0.80), static_cast<int>(0.06 * w), cv::Scalar(0), cv::FILLED, cv::LINE_AA);  // sound hole
  cv::Mat f, m3;
  tex.convertTo(f, CV_32FC3, 1.0 / 255);
  cv::Mat mf;
  mask.convertTo(mf, CV_32F, (1.0 - outside) / 255.0, outside);
  cv::cvtColor(mf, m3, cv::COLOR_GRAY2BGR);
  cv::multiply(f, m3, f);
  f.convertTo(tex, CV_8UC3, 255.0);
  if (!cv::imwrite(out, tex)) {
    std::cerr << "stickies-app-assets: cannot write '" << out << "'\n";
    return 1;
  }
  std::cout << out << ": guitar outline on " << in << " (" << w << "x" << h << ")\n";
  return 0;
}

int makeFrame(const std::string& out, int size) {
  cv::Mat m(size, size, CV_8UC3, cv::Scalar::all(0));
  cv::rectangle(m, {0, 0}, {size - 1, size - 1}, cv::Scalar(255, 255, 255), std::max(2, size / 100));
  if (!cv::imwrite(out, m)) {
    std::cerr << "stickies-app-assets: cannot write '" << out << "'\n";
    return 1;
  }
  return 0;
}

int extractFrames(const std::string& video, const std::string& prefix, int every) {
  cv::VideoCapture cap(video);
  if (!cap.isOpened()) {
    std::cerr << "stickies-app-assets: cannot open video '" << video << "'\n";
    return 1;
  }
  cv::Mat f;
  int i = 0, written = 0;
  for (; cap.read(f); ++i)
    if (i % every == 0 && cv::imwrite(prefix + "_" + std::to_string(i) + ".png", f)) ++written;
  std::cout << video << ": " << i << " frames, " << written << " written\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stickies-app-assets: run-time files of the applications (configs/apps)"};
  app.require_subcommand(1);
  std::string out, in;
  double seconds = 6, fps = 24, outside = 0.08;
  int size = 256;
  auto* video = app.add_subcommand("video", "a generated colour video (MJPG)");
  video->add_option("out", out, "output .avi")->required();
  video->add_option("--duration-s", seconds, "length, s")->check(CLI::Range(0.1, 600.0));
  // The old spelling: still accepted, hidden from --help, warned about below.
  auto* old_seconds = video->add_option("--seconds", seconds)->check(CLI::Range(0.1, 600.0))->group("");
  video->add_option("--fps", fps, "frame rate")->check(CLI::Range(1.0, 120.0));
  video->add_option("--size", size, "square frame size, px")->check(CLI::Range(16, 2048));
  auto* guitar = app.add_subcommand("guitar", "a print cut to a guitar's outline");
  guitar->add_option("in", in, "texture image")->required();
  guitar->add_option("out", out, "output image")->required();
  guitar->add_option("--outside", outside, "reflectance scale outside the outline")->check(CLI::Range(0.0, 1.0));
  auto* frame = app.add_subcommand("frame", "black content with a border");
  frame->add_option("out", out, "output image")->required();
  frame->add_option("--size", size, "square size, px")->check(CLI::Range(16, 8192));
  int every = 10;
  auto* frames = app.add_subcommand("frames", "every n-th frame of a video as PNG");
  frames->add_option("video", in, "video file")->required();
  frames->add_option("prefix", out, "output prefix")->required();
  frames->add_option("--every", every, "take every n-th frame")->check(CLI::Range(1, 100000));
  app.set_version_flag("--version", "stickies-app-assets " STICKIES_VERSION);
  CLI11_PARSE(app, argc, argv);
  if (old_seconds->count() > 0) std::cerr << "stickies-app-assets: --seconds is deprecated, use --duration-s\n";
  if (*frames) return extractFrames(in, out, every);
  if (*video) return makeVideo(out, seconds, fps, size);
  if (*guitar) return makeGuitar(in, out, outside);
  return makeFrame(out, size);
}

#include "content/content_config.h"

#include <filesystem>
#include <set>

#include "content/animation_source.h"
#include "content/audio_spectrum_source.h"
#include "content/image_source.h"
#include "content/video_file_source.h"

namespace stickies::content {
namespace {

double unitLevel(const Config& c, const std::string& key, double def) {
  const double v = c.get<double>(key, def);
  if (!(v >= 0.0 && v <= 1.0)) throw ConfigError(c.where(key) + ": must be in [0, 1]");
  return v;
}

std::string absolute(const std::string& p) {
  return p.empty() ? p : std::filesystem::absolute(p).lexically_normal().string();
}

}  // namespace

ContentSpec parseContentSpec(const Config& c) {
  c.rejectUnknown({"source", "image", "video", "video_max_frames", "audio", "bands", "animation_period_s", "width",
                   "height", "sequence", "content_level", "fiducial_level", "annotations"});
  ContentSpec s;
  s.source = c.get<std::string>("source", s.source);
  if (s.source != "image" && s.source != "video" && s.source != "animation" && s.source != "audio_spectrum")
    throw ConfigError(c.where("source") + ": expected image, video, animation or audio_spectrum, got '" + s.source +
                      "'");
  s.image = absolute(c.get<std::string>("image", ""));
  s.video = absolute(c.get<std::string>("video", ""));
  s.audio = absolute(c.get<std::string>("audio", ""));
  if (s.source == "video" && s.video.empty()) throw ConfigError(c.where("video") + ": source video needs a file");
  if (s.source == "audio_spectrum" && s.audio.empty())
    throw ConfigError(c.where("audio") + ": source audio_spectrum needs a WAV file");
  s.width = c.get<int>("width", s.width);
  s.height = c.get<int>("height", s.height);
  if (s.width < 8 || s.height < 8 || s.width > 8192 || s.height > 8192)
    throw ConfigError(c.where("width") + ": content size must be in [8, 8192]");
  s.video_max_frames = c.get<int>("video_max_frames", s.video_max_frames);
  if (s.video_max_frames < 1 || s.video_max_frames > 10000)
    throw ConfigError(c.where("video_max_frames") + ": must be in [1, 10000]");
  s.bands = c.get<int>("bands", s.bands);
  if (s.bands < 1 || s.bands > 256) throw ConfigError(c.where("bands") + ": must be in [1, 256]");
  s.animation_period_s = c.get<double>("animation_period_s", s.animation_period_s);
  if (!(s.animation_period_s > 0)) throw ConfigError(c.where("animation_period_s") + ": must be > 0");
  if (c.has("sequence")) {
    const YAML::Node n = c.node()["sequence"];
    try {
      if (n.IsSequence()) {
        s.sequence_name = "custom";
        s.sequence_tokens = c.get<std::vector<std::string>>("sequence");
        (void)BitplaneSequence::parse(s.sequence_tokens);
      } else {
        s.sequence_name = c.get<std::string>("sequence");
        if (s.sequence_name != "grey") s.sequence_tokens = BitplaneSequence::named(s.sequence_name).tokens();
      }
    } catch (const std::invalid_argument& e) {
      throw ConfigError(c.where("sequence") + ": " + e.what());
    }
  }
  s.contrast.content_level = unitLevel(c, "content_level", 1.0);
  s.contrast.fiducial_level = unitLevel(c, "fiducial_level", 1.0);
  const Config a = c.sectionOr("annotations");
  a.rejectUnknown({"anchors", "radius_px"});
  s.anchor_radius_px = a.get<double>("radius_px", s.anchor_radius_px);
  if (!(s.anchor_radius_px >= 1 && s.anchor_radius_px <= 100))
    throw ConfigError(a.where("radius_px") + ": must be in [1, 100]");
  if (a.has("anchors")) {
    const YAML::Node list = a.node()["anchors"];
    if (!list.IsSequence()) throw ConfigError(a.where("anchors") + ": expected a list of {label, texel, colour}");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string key = "anchors[" + std::to_string(i) + "]";
      const YAML::Node e = list[i];
      Anchor an;
      try {
        if (!e.IsMap() || !e["texel"]) throw ConfigError("needs texel: [x, y] (texture px)");
        const auto t = e["texel"].as<std::vector<double>>();
        if (t.size() != 2 || !std::isfinite(t[0]) || !std::isfinite(t[1]))
          throw ConfigError("texel: expected [x, y] (texture px)");
        an.texel = Vec2(t[0], t[1]);
        if (e["label"]) an.label = e["label"].as<std::string>();
        if (e["colour"]) {
          const auto col = e["colour"].as<std::vector<double>>();
          if (col.size() != 3) throw ConfigError("colour: expected [b, g, r], 0..255");
          for (double v : col)
            if (!(v >= 0 && v <= 255)) throw ConfigError("colour: expected [b, g, r], 0..255");
          an.bgr = cv::Scalar(col[0], col[1], col[2]);
        }
      } catch (const ConfigError& err) {
        throw ConfigError(a.where(key) + ": " + err.what());
      } catch (const YAML::Exception& err) {
        throw ConfigError(a.where(key) + ": " + err.what());
      }
      s.anchors.push_back(an);
    }
  }
  return s;
}

BitplaneSequence sequenceOf(const ContentSpec& spec, const Config& c, int binary_per_camera) {
  BitplaneSequence q = BitplaneSequence::parse(spec.sequence_tokens.empty() ? BitplaneSequence::named("paper4").tokens()
                                                                            : spec.sequence_tokens);
  if (!q.fiducialEvery(binary_per_camera))
    throw ConfigError(c.where("sequence") + ": the fiducial slots must be every " + std::to_string(binary_per_camera) +
                      "-th binary frame (rig.binary_per_camera) and the length a multiple of it");
  if (q.fiducialSlots() % 2 != 0)
    throw ConfigError(c.where("sequence") + ": an odd number of fiducial slots: F and ~F would not average out");
  return q;
}

std::unique_ptr<ContentSource> openContent(const ContentSpec& s, const Config& c) {
  const cv::Size size(s.width, s.height);
  std::string key = "image";
  try {
    if (s.source == "video") {
      key = "video";
      return std::make_unique<VideoFileSource>(s.video, size, s.video_max_frames);
    }
    if (s.source == "audio_spectrum") {
      key = "audio";
      SpectrumStyle st;
      st.bands = s.bands;
      return std::make_unique<AudioSpectrumSource>(s.audio, size, st);
    }
    if (s.source == "animation") {
      key = "source";
      return std::make_unique<AnimationSource>(size, s.animation_period_s);
    }
    return std::make_unique<ImageSource>(s.image, size);
  } catch (const std::exception& e) {
    throw ConfigError(c.where(key) + ": " + e.what());
  }
}

}  // namespace stickies::content

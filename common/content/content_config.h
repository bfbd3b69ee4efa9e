#pragma once
// The content settings (config section projector.content) and the source
// they name. Read by rig_sim (observer view) and by the projector's window
// backend, so both show the same content.
//
//   projector.content:
//     source: image          # image | video | animation | audio_spectrum
//     image: PATH            # source image ("" = a generated test card)
//     video: PATH            # source video (looped; decoded once at start)
//     video_max_frames: 300
//     audio: PATH            # source audio_spectrum: a WAV file
//     bands: 24              # audio_spectrum bars
//     animation_period_s: 2  # source animation
//     width: 512, height: 512          # content px
//     sequence: grey         # grey (one channel, no bitplanes: the default) |
//                            # paper4 | bitplanes24 | [R7, G7, ..., F, ...]
//     content_level: 1.0     # light of the content frames, [0, 1]
//     fiducial_level: 1.0    # light of the fiducial slots in the observer view, [0, 1]
//     annotations:           # anchors in texture px of the surface's print
//       radius_px: 8
//       anchors: [{label: Tokyo, texel: [x, y], colour: [b, g, r]}, ...]
#include <memory>
#include <string>
#include <vector>

#include "content/annotation_overlay.h"
#include "content/bitplane_sequence.h"
#include "content/content_source.h"
#include "content/observer_picture.h"
#include "util/config.h"

namespace stickies::content {

struct ContentSpec {
  std::string source = "image";
  std::string image, video, audio;
  int width = 512, height = 512;
  int video_max_frames = 300;
  int bands = 24;
  double animation_period_s = 2.0;
  std::string sequence_name = "grey";           ///< "grey", a named sequence, or "custom"
  std::vector<std::string> sequence_tokens;     ///< the parsed sequence's tokens (empty for grey)
  ContrastSettings contrast;
  std::vector<Anchor> anchors;
  double anchor_radius_px = 8.0;
  bool colour() const { return sequence_name != "grey"; }
};

/// Parses `content` (the projector.content section; may be empty). Unknown
/// keys and bad values: ConfigError naming the file and the key. Files are
/// not opened here (openContent does).
ContentSpec parseContentSpec(const Config& content);

/// The sequence of a colour spec (ConfigError naming the key when
/// `binary_per_camera` does not match its fiducial slots).
BitplaneSequence sequenceOf(const ContentSpec& spec, const Config& content, int binary_per_camera);

/// Opens the source; an unreadable file is a ConfigError naming the key and the file.
std::unique_ptr<ContentSource> openContent(const ContentSpec& spec, const Config& content);

}  // namespace stickies::content

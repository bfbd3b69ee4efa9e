#pragma once
// The observer view: a person's view of the sheet, published every few
// frames on the bulk URL. What the projector shows averaged over its binary
// frames (the content of projector.content, common/content), rendered with
// no sensor noise, a brighter exposure than the camera's 400 us and the
// observer's room light, then encoded for display with gamma 1/2.2 (the
// renderer's values are linear). Only this view depends on the content; the
// camera's frames do not.
#include <array>
#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "content/annotation_overlay.h"
#include "content/content_config.h"
#include "content/content_source.h"
#include "content/observer_picture.h"
#include "rig/projector_timeline.h"
#include "rig/renderer.h"
#include "rig/scene.h"
#include "sim_config.h"
#include "tracking/fiducial_pattern.h"
#include "util/config.h"

namespace stickies::rig_sim {

class ObserverView {
 public:
  /// Reads projector.content from `root` (ConfigError naming the key for
  /// anything wrong, an unreadable file included). `scene` must outlive this.
  ObserverView(const Config& root, const SimConfig& sc, const FiducialLayout& layout, const rig::Scene& scene);

  /// Bytes per pixel of the view: 1 grey, 3 BGR (a colour sequence is configured).
  int bytesPerPixel() const { return picture_ ? 3 : 1; }
  /// The static grey content's size, px.
  cv::Size contentSize() const { return content_.size(); }

  /// Renders the view of `st` at `g` into `out` (camera size, row-major,
  /// bytesPerPixel() per px). `seq` seeds the renderer, `content_t` is the
  /// content's time (s), `anchor_texels` the sheet points the annotations
  /// follow (null: none yet).
  void render(const rig::FrameGeometry& g, const rig::ShownState& st, int64_t seq, double content_t,
              const Quad* anchor_texels, uint8_t* out);

 private:
  void renderColour(const rig::FrameGeometry& g, const rig::ShownState& st, int64_t seq, double content_t,
                    const Quad* anchor_texels, uint8_t* out);
  void renderGrey(const rig::FrameGeometry& g, const rig::ShownState& st, int64_t seq, uint8_t* out);

  double content_share_;  ///< share of the binary frames that show content
  rig::Renderer renderer_;
  cv::Size cam_, proj_;
  cv::Mat pattern_, scratch_, content_, display_lut_;
  content::ContentSpec spec_;
  std::unique_ptr<content::ContentSource> source_;   ///< null: the static grey content_
  std::optional<content::ObserverPicture> picture_;  ///< colour observer (a sequence is configured)
  content::AnnotationOverlay overlay_;
  std::array<cv::Mat, 3> channels_;
};

}  // namespace stickies::rig_sim

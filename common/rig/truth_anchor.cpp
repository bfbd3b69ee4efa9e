#include "rig/truth_anchor.h"

#include "geometry/homography.h"

namespace stickies::rig {

std::optional<Quad> litTexels(const FrameGeometry& g, const Quad& projector_px) {
  if (!g.homographies.plane_visible) return std::nullopt;
  const std::optional<Quad> cam = projectorToCamera(g, projector_px);
  if (!cam) return std::nullopt;
  Quad texels;
  for (int i = 0; i < 4; ++i) texels[i] = applyH(g.homographies.cam_to_texel, (*cam)[i]);
  if (!allFinite(texels)) return std::nullopt;
  return texels;
}

void TruthAnchor::recordAruco(int64_t frame, const std::optional<Quad>& texels) {
  Recorded& r = history_[static_cast<size_t>(frame % kHistory)];
  r.frame = frame;
  r.texels = texels;
}

TruthAnchor::Outcome TruthAnchor::onTemplates(Templates kind, int64_t seq) {
  if (kind != Templates::kInitialisation) return Outcome::kKept;
  for (int back = 1; back <= kLookBack && seq >= back; ++back) {
    const int64_t frame = seq - back;
    const Recorded& r = history_[static_cast<size_t>(frame % kHistory)];
    if (r.frame == frame && r.texels) {
      active_ = r.texels;
      return Outcome::kAdopted;
    }
  }
  return Outcome::kNoArucoFrame;
}

}  // namespace stickies::rig

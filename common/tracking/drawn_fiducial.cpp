#include "tracking/drawn_fiducial.h"

namespace stickies {

void DrawnFiducial::setHomography(const Mat3& h_pc) {
  if (isUsableHomography(h_pc)) h_pc_ = h_pc;
}

void DrawnFiducial::trusted(const Quad& cam, const Quad& drawn) {
  if (const auto h = homographyFrom4(cam, drawn); h && isUsableHomography(*h)) h_pc_ = *h;
}

std::optional<Quad> DrawnFiducial::expected(const Quad& drawn) const {
  if (!h_pc_ || !allFinite(drawn)) return std::nullopt;
  const Quad q = applyH(h_pc_->inverse(), drawn);
  if (checkQuad(q) != QuadStatus::kOk) return std::nullopt;
  return q;
}

Quad DrawnFiducial::start(const Quad& drawn, const Quad& last, const std::optional<Quad>& last_drawn) const {
  if (!last_drawn) return last;
  const auto now = expected(drawn), before = expected(*last_drawn);
  if (!now || !before || !allFinite(last) || maxCornerDistance(*now, *before) <= kJumpPx) return last;
  Quad moved = last;
  for (size_t i = 0; i < moved.size(); ++i) moved[i] += (*now)[i] - (*before)[i];
  return checkQuad(moved) == QuadStatus::kOk ? moved : last;
}

bool DrawnFiducial::asDrawn(const Quad& tracked, const Quad& drawn, double tolerance_px) const {
  const auto e = expected(drawn);
  return e && cornerRms(*e, tracked) <= tolerance_px;
}

}  // namespace stickies

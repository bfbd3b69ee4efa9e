#include "tracking/surface_prediction.h"

#include <algorithm>

namespace stickies {

void SurfacePrediction::tracked(int64_t seq, const Quad& surface) {
  if (!allFinite(surface)) return;
  if (count_ > 0 && seq <= newest().seq) return;
  ring_[static_cast<size_t>(next_)] = {seq, surface};
  next_ = (next_ + 1) % kHistory;
  count_ = std::min(count_ + 1, kHistory);
}

const SurfacePrediction::Pose& SurfacePrediction::newest() const {
  return ring_[static_cast<size_t>((next_ + kHistory - 1) % kHistory)];
}

const SurfacePrediction::Pose* SurfacePrediction::oldestInWindow() const {
  const int64_t newest_seq = newest().seq;
  for (int k = count_; k >= 2; --k) {  // oldest first
    const Pose& p = ring_[static_cast<size_t>((next_ + kHistory - k) % kHistory)];
    if (newest_seq - p.seq <= kWindow) return &p;
  }
  return nullptr;
}

bool SurfacePrediction::hasVelocity() const { return count_ >= 2 && oldestInWindow() != nullptr; }

std::vector<Quad> SurfacePrediction::starts(int64_t seq, int64_t max_frames) const {
  std::vector<Quad> out;
  if (count_ == 0) return out;
  const Pose& last = newest();
  const Pose* first = count_ >= 2 ? oldestInWindow() : nullptr;
  const int64_t ahead = std::clamp<int64_t>(seq - last.seq, 0, max_frames);
  if (first && ahead > 0) {
    const double k = static_cast<double>(ahead) / static_cast<double>(last.seq - first->seq);
    Quad predicted, half;
    for (int i = 0; i < 4; ++i) {
      const Vec2 step = (last.q[i] - first->q[i]) * k;
      predicted[i] = last.q[i] + step;
      half[i] = last.q[i] + 0.5 * step;
    }
    out.push_back(predicted);
    out.push_back(half);
  }
  out.push_back(last.q);
  return out;
}

}  // namespace stickies

#include "support/surface_pairing.h"

#include <utility>

namespace stickies::support {

SurfacePairing::SurfacePairing(Look look, size_t capacity, int64_t max_wait_us)
    : look_(std::move(look)), slots_(capacity < 1 ? 1 : capacity), max_wait_us_(max_wait_us) {}

void SurfacePairing::release() {
  look_(slots_[head_].answer);
  head_ = (head_ + 1) % slots_.size();
  --count_;
}

void SurfacePairing::onSurface(const surface_t& s, int64_t newest_frame_seq, int64_t now_us) {
  // Behind a waiting answer a newer one waits too: answers keep their order.
  if (count_ == 0 && s.seq <= newest_frame_seq) {
    look_(s);
    return;
  }
  if (count_ == slots_.size()) {
    ++gave_up_;
    release();
  }
  ++waited_;
  Waiting& w = slots_[(head_ + count_) % slots_.size()];
  w.answer = s;  // the slot's strings keep their buffers
  w.since_us = now_us;
  ++count_;
}

void SurfacePairing::onFrame(int64_t seq) {
  while (count_ > 0 && front().answer.seq <= seq) release();
}

void SurfacePairing::tick(int64_t now_us) {
  while (count_ > 0 && now_us - front().since_us > max_wait_us_) {
    ++gave_up_;
    release();
  }
}

}  // namespace stickies::support

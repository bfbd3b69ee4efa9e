#include "tracking/lock_check.h"

#include <cmath>

namespace stickies {

LockVerdict LockCheck::update(double ncc) {
  if (verdict_ == LockVerdict::kWrong || !(cfg_.min_ncc > 0) || std::isnan(ncc)) return verdict_;
  if (ncc >= cfg_.min_ncc) {
    doubtful_ = 0;
    verdict_ = LockVerdict::kTrusted;
    return verdict_;
  }
  ++doubtful_;
  verdict_ = doubtful_ >= cfg_.frames ? LockVerdict::kWrong : LockVerdict::kDoubtful;
  return verdict_;
}

double lockNcc(const esm::TemplatePoints& tp, const esm::Scratch& s) {
  double n = 0, st = 0, sv = 0, stt = 0, svv = 0, stv = 0;
  for (int i = 0; i < tp.count; ++i) {
    if (s.valid[static_cast<size_t>(i)] == 0.0f) continue;
    const double t = tp.t[static_cast<size_t>(i)], v = s.val[static_cast<size_t>(i)];
    n += 1, st += t, sv += v, stt += t * t, svv += v * v, stv += t * v;
  }
  if (n < 16) return NAN;
  const double vt = stt - st * st / n, vv = svv - sv * sv / n, cov = stv - st * sv / n;
  if (!(vt > 1e-6 * n)) return NAN;  // a flat template: nothing to judge by
  if (!(vv > 1e-6 * n)) return 0.0;  // a textured template on a flat patch
  return cov / std::sqrt(vt * vv);
}

}  // namespace stickies

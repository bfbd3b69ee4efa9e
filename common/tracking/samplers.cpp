#include "tracking/samplers.h"

namespace stickies {

int CameraSampler::warp(const Mat3& P, const esm::TemplatePoints& tp, esm::Scratch& s) const {
  Mat3 Pr = P;
  // Into ROI texel coordinates.
  Pr.row(0) -= roi->x0() * P.row(2);
  Pr.row(1) -= roi->y0() * P.row(2);
  const HomographyF H(Pr);
  const RoiTexel* tex = roi->texels();
  const int w = roi->width(), h = roi->height();
  int n = 0;
  for (int i = 0; i < tp.count; ++i) {
    float x, y, a, b, c, d, v, gx, gy;
    if (H.map(tp.u[i], tp.v[i], x, y, a, b, c, d) && sampleTexel(tex, w, h, x, y, v, gx, gy)) {
      s.val[i] = v;
      s.gu[i] = gx * a + gy * c;
      s.gv[i] = gx * b + gy * d;
      s.valid[i] = 1.0f;
      ++n;
    } else {
      s.val[i] = s.gu[i] = s.gv[i] = s.valid[i] = 0.0f;
    }
  }
  return n;
}

int NormalisedSampler::warp(const Mat3& P, const esm::TemplatePoints& tp, esm::Scratch& s) const {
  Mat3 Pr = P;
  Pr.row(0) -= roi->x0() * P.row(2);
  Pr.row(1) -= roi->y0() * P.row(2);
  const HomographyF H(Pr);
  const HomographyF G(camera_to_iminus * P);
  const RoiTexel* tex = roi->texels();
  const int w = roi->width(), h = roi->height();
  int n = 0;
  for (int i = 0; i < tp.count; ++i) {
    float x, y, a, b, c, d, v, gx, gy;
    float mx, my, ma, mb, mc, md, mv, mgx, mgy;
    if (H.map(tp.u[i], tp.v[i], x, y, a, b, c, d) && sampleTexel(tex, w, h, x, y, v, gx, gy) &&
        G.map(tp.u[i], tp.v[i], mx, my, ma, mb, mc, md) &&
        sampleTexel(iminus->texels.data(), iminus->width, iminus->height, mx, my, mv, mgx, mgy) &&
        mv >= min_iminus) {
      const float inv = 1.0f / mv;
      const float nv = v * inv;
      // d(I/M) = dI/M - I dM/M^2, each through its own warp's Jacobian.
      const float iu = gx * a + gy * c, iv = gx * b + gy * d;
      const float mu = mgx * ma + mgy * mc, mvv = mgx * mb + mgy * md;
      s.val[i] = nv;
      s.gu[i] = (iu - nv * mu) * inv;
      s.gv[i] = (iv - nv * mvv) * inv;
      s.valid[i] = 1.0f;
      ++n;
    } else {
      s.val[i] = s.gu[i] = s.gv[i] = s.valid[i] = 0.0f;
    }
  }
  return n;
}

}  // namespace stickies

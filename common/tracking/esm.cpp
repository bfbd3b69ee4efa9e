#include "tracking/esm.h"

#include <Eigen/Dense>

#include "geometry/sl3.h"

namespace stickies::esm {

std::string_view toString(Status s) {
  switch (s) {
    case Status::kConverged: return "converged";
    case Status::kMaxIterations: return "max_iterations";
    case Status::kDiverged: return "diverged";
    case Status::kInvalid: return "invalid";
  }
  return "unknown";
}

void TemplatePoints::reserve(int n) {
  for (auto* a : {&u, &v, &t, &tgu, &tgv}) a->reserve(static_cast<size_t>(n));
}

void TemplatePoints::push(float pu, float pv, float pt, float pgu, float pgv) {
  // Vectors only grow (to their reserved capacity); count marks the live part.
  auto put = [this](std::vector<float>& a, float x) {
    if (static_cast<int>(a.size()) > count)
      a[count] = x;
    else
      a.push_back(x);
  };
  put(u, pu);
  put(v, pv);
  put(t, pt);
  put(tgu, pgu);
  put(tgv, pgv);
  ++count;
}

// Padded by 64 floats (a full vector of the widest target, with room): the
// SIMD kernels store whole vectors past the last point.
constexpr size_t kPad = 64;

void DivisorBuffers::reserve(int n) {
  for (auto* a : {&v, &gu, &gv, &valid}) a->assign(static_cast<size_t>(n) + kPad, 0.0f);
}

void Scratch::reserve(int n) {
  for (auto* a : {&val, &gu, &gv, &valid}) a->assign(static_cast<size_t>(n) + kPad, 0.0f);
  divisor.reserve(n);
}

namespace {
const Quad kCentredSquare = {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)};
}

Quad poseCorners(const Mat3& P) { return applyH(P, kCentredSquare); }

std::optional<Mat3> poseFromCorners(const Quad& corners) { return homographyFrom4(kCentredSquare, corners); }

void accumulateNormalEquationsScalar(const TemplatePoints& tp, const Scratch& s, float gain, float image_share,
                                     NormalEquations& out) {
  for (auto& row : out.JtJ)
    for (double& x : row) x = 0.0;
  for (double& x : out.Jtr) x = 0.0;
  out.rtr = 0.0;
  out.n = 0;
  for (int i = 0; i < tp.count; ++i) {
    if (s.valid[i] == 0.0f) continue;
    const double r = gain * s.val[i] - tp.t[i];
    const double eu = image_share * gain * s.gu[i] + (1.0 - image_share) * tp.tgu[i];
    const double ev = image_share * gain * s.gv[i] + (1.0 - image_share) * tp.tgv[i];
    double j[8];
    sl3WarpJacobianRow<double>(tp.u[i], tp.v[i], eu, ev, j);
    for (int a = 0; a < 8; ++a) {
      out.Jtr[a] += j[a] * r;
      for (int b = 0; b < 8; ++b) out.JtJ[a][b] += j[a] * j[b];
    }
    out.rtr += r * r;
    ++out.n;
  }
}

float uniformGain(const TemplatePoints& tp, const Scratch& s) {
  float st = 0.0f, si = 0.0f;  // a few thousand 8-bit-range terms: float is enough
  const float* w = s.valid.data();
  const float* t = tp.t.data();
  const float* v = s.val.data();
#pragma omp simd reduction(+ : st, si)
  for (int i = 0; i < tp.count; ++i) {
    st += w[i] * t[i];
    si += w[i] * v[i];
  }
  return si > 1e-6f ? st / si : 1.0f;
}

bool solveIncrement(const NormalEquations& ne, Mat3& pose) {
  Eigen::Matrix<double, 8, 8> A;
  Vec8 b;
  for (int a = 0; a < 8; ++a) {
    b(a) = -ne.Jtr[a];
    for (int c = 0; c < 8; ++c) A(a, c) = ne.JtJ[a][c];
  }
  if (!A.allFinite() || !b.allFinite()) return false;
  const Eigen::LDLT<Eigen::Matrix<double, 8, 8>> ldlt(A);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  // Reject a numerically singular system (e.g. a textureless template).
  const auto dv = ldlt.vectorD();
  if (!(dv.minCoeff() > 1e-12 * std::max(dv.maxCoeff(), 1e-300))) return false;
  const Vec8 x = ldlt.solve(b);
  if (!x.allFinite()) return false;
  const Mat3 next = pose * sl3Exp(x);
  if (!next.allFinite()) return false;
  pose = next;
  return true;
}

}  // namespace stickies::esm

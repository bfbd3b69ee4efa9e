// STICKIES_TEMPLATES as the trackers, stickies-replay and the controller
// receive it: decodeMessage, templatesFromMessage (sizes, finite values,
// valid quad) and the controller's init-rectangle check.
// Invariants: accepted templates are square CV_32FC1 of the announced size
// with finite values and a finite surface quad, and encode back to the same
// template fields.
#include <opencv2/core.hpp>

#include "controller_logic.h"
#include "fuzz_support.h"
#include "stickies/templates_t.hpp"
#include "support/convert.h"
#include "support/lcm_decode.h"
#include "support/templates_msg.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stickies;
  fuzz::quietLogs();
  static templates_t m;
  const std::string bytes = fuzz::lcmBytes<templates_t>(data, size);
  if (support::decodeMessage(m, bytes.data(), bytes.size()) < 0) return 0;
  FUZZ_CHECK(m.n <= 0 || static_cast<size_t>(m.n) * sizeof(float) <= bytes.size());
  std::string why;
  const auto t = support::templatesFromMessage(m, &why);
  if (t) {
    FUZZ_CHECK(t->iplus.type() == CV_32FC1 && t->iplus.rows == m.size && t->iplus.cols == m.size);
    FUZZ_CHECK(t->iminus.size() == t->iplus.size());
    FUZZ_CHECK(cv::checkRange(t->iplus) && cv::checkRange(t->iminus));
    FUZZ_CHECK(std::isfinite(t->iplus_mean) && std::isfinite(t->iminus_mean));
    FUZZ_CHECK(support::allFinite(t->surface_corners));
    templates_t back = m;
    FUZZ_CHECK(support::templatesToMessage(*t, back));
    FUZZ_CHECK(back.n == m.n && back.iplus == m.iplus && back.iminus == m.iminus);
  } else {
    FUZZ_CHECK(!why.empty());
  }
  // The controller on its own (its init rectangle check), then one frame.
  control::ControllerConfig cc;
  cc.type = "predictive";
  QuadLimits limits;
  limits.image_width = 1024;
  limits.image_height = 768;
  limits.min_area = 100;
  controller::ControllerLogic logic(cc, limits);
  logic.onTemplates(m);
  fiducial_t f{};
  f.seq = m.seq;
  f.templates_id = m.id;
  const projector_cmd_t& c = logic.onFiducial(f);
  if (c.mode == projector_cmd_t::MODE_TRACK) {
    FUZZ_CHECK(checkQuad(support::toQuad(c.fiducial_corners), limits) == QuadStatus::kOk);
  }
  return 0;
}

std::vector<std::string> stickies::fuzz::seeds() {
  std::vector<std::string> s;
  templates_t m{};
  m.id = 7;
  m.seq = 3;
  m.request_id = -1;
  const double rect[4][2] = {{312, 184}, {712, 184}, {712, 584}, {312, 584}};
  const double surf[4][2] = {{100, 80}, {300, 82}, {298, 260}, {102, 258}};
  std::memcpy(m.projector_rect, rect, sizeof rect);
  std::memcpy(m.surface_corners, surf, sizeof surf);
  m.h_pc[0][0] = m.h_pc[1][1] = m.h_pc[2][2] = 1;
  m.size = 8;
  m.n = 64;
  m.iplus.assign(64, 200.0f);
  m.iminus.assign(64, 20.0f);
  m.iplus_mean = 200;
  m.iminus_mean = 20;
  s.push_back(lcmSeed(m));
  m.resume = true;
  m.resume_seq = 2;
  std::memcpy(m.resume_surface_corners, surf, sizeof surf);
  std::memcpy(m.resume_fiducial_corners, surf, sizeof surf);
  std::memcpy(m.resume_projector_corners, rect, sizeof rect);
  s.push_back(lcmSeed(m));
  m.size = 0;
  m.n = 0;
  m.iplus.clear();
  m.iminus.clear();
  s.push_back(lcmSeed(m));
  return s;
}

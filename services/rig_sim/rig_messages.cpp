#include "rig_messages.h"

#include <algorithm>
#include <cstring>

#include "stickies/projector_cmd_t.hpp"
#include "support/clock.h"
#include "support/convert.h"

namespace stickies::rig_sim {

frame_t cameraFrameTemplate(const SimConfig& sc) {
  frame_t m{};
  m.transport = frame_t::TRANSPORT_SHM;
  m.ring = sc.camera_ring;
  m.width = static_cast<int16_t>(sc.rig.camera.intrinsics().width_px);
  m.height = static_cast<int16_t>(sc.rig.camera.intrinsics().height_px);
  m.exposure_us = static_cast<float>(1e6 / (sc.camera_fps * sc.binary_per_camera));
  m.gain = static_cast<float>(sc.rig.render.gain);
  m.data_size = 0;
  return m;
}

frame_t observerFrameTemplate(const frame_t& camera, int bytes_per_px) {
  frame_t m = camera;
  m.transport = frame_t::TRANSPORT_INLINE;
  m.ring.clear();
  m.pattern = frame_t::PATTERN_OBSERVER;
  m.roi_x = m.roi_y = 0;
  m.roi_width = camera.width;
  m.roi_height = camera.height;
  m.data_size = bytes_per_px * camera.width * camera.height;
  m.data.resize(static_cast<size_t>(m.data_size));
  return m;
}

truth_t truthTemplate(int binary_per_camera) {
  truth_t m{};
  const size_t n = static_cast<size_t>(binary_per_camera);
  m.shown_cmd_seq.reserve(n);
  m.shown_binary_frames.reserve(n);
  m.shown_alignment_rms_px.reserve(n);
  m.shown_alignment_max_px.reserve(n);
  return m;
}

void fillTruth(truth_t& m, const frame_t& cam, const rig::FrameGeometry& g, const rig::ShownState& st,
               const rig::ExposureTruth& truth, const std::vector<rig::ShownInterval>& ended) {
  m.seq = cam.seq;
  m.sim_time_us = cam.sim_time_us;
  m.exposure_utime = cam.exposure_utime;
  m.pattern = cam.pattern;
  m.projector_cmd_seq = st.cmd_seq;
  m.surface_valid = truth.surface.valid;
  support::fromQuad(truth.surface.corners, m.surface_corners);
  m.fiducial_valid = truth.fiducial.has_value();
  static const Quad kNone{Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};  // Quad{} is not zeroed (Eigen)
  support::fromQuad(truth.fiducial ? *truth.fiducial : kNone, m.fiducial_corners);
  std::memcpy(m.projector_corners, cam.projector_corners, sizeof m.projector_corners);
  m.alignment_rms_px = truth.alignment_rms_px;
  const rig::Vec3 p = g.plane_to_world.t;
  const rig::Vec3 r = rig::rpyDegFromRotation(g.plane_to_world.R);
  for (int i = 0; i < 3; ++i) m.plane_position_mm[i] = p[i], m.plane_rotation_deg[i] = r[i];
  m.shown_n = static_cast<int16_t>(ended.size());
  m.shown_cmd_seq.clear();
  m.shown_binary_frames.clear();
  m.shown_alignment_rms_px.clear();
  m.shown_alignment_max_px.clear();
  for (const rig::ShownInterval& iv : ended) {
    m.shown_cmd_seq.push_back(iv.cmd_seq);
    m.shown_binary_frames.push_back(iv.binary_frames);
    m.shown_alignment_rms_px.push_back(iv.rms_px);
    m.shown_alignment_max_px.push_back(iv.max_px);
  }
}

run_t runMessage(const SimConfig& sc, const Config& root, int8_t state, int64_t frames, cv::Size content) {
  run_t r;
  r.utime = support::nowUtime();
  r.state = state;
  r.frames = frames;
  r.camera_fps = sc.camera_fps;
  r.binary_fps = sc.camera_fps * sc.binary_per_camera;
  r.latency_frames = sc.latency_frames;
  r.clock = sc.clock;
  r.seed = sc.seed;
  r.content_width = static_cast<int16_t>(content.width);
  r.content_height = static_cast<int16_t>(content.height);
  YAML::Emitter e;
  e << root.node();
  r.config_yaml = e.c_str();
  return r;
}

projector_device_status_t deviceStatus(const rig::ShownState& st, int64_t frame, int binary_per_camera) {
  projector_device_status_t m{};
  m.utime = support::nowUtime();
  m.binary_frame = frame * binary_per_camera;
  m.mode = st.mode == rig::ProjectorMode::kTrack  ? projector_cmd_t::MODE_TRACK
           : st.mode == rig::ProjectorMode::kInit ? projector_cmd_t::MODE_INIT
                                                  : projector_cmd_t::MODE_BLANK;
  m.cmd_seq = st.cmd_seq;
  m.first_binary_frame = std::min(st.cmd_since, frame) * binary_per_camera;
  const int64_t start = st.mode == rig::ProjectorMode::kTrack ? st.mode_since - (st.mode_since % 2) : st.mode_since;
  m.sequence_start_binary_frame = std::min(start, frame) * binary_per_camera;
  return m;
}

}  // namespace stickies::rig_sim

#pragma once
// rig_sim's messages filled from the library types; publishing stays in
// main.cpp. The camera and observer frames are templates whose per-frame
// fields the rig sets as it renders.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "rig/projector_timeline.h"
#include "rig/scene.h"
#include "rig/shown_alignment.h"
#include "sim_config.h"
#include "stickies/frame_t.hpp"
#include "stickies/projector_device_status_t.hpp"
#include "stickies/run_t.hpp"
#include "stickies/truth_t.hpp"
#include "util/config.h"

namespace stickies::rig_sim {

/// The virtual camera's frame (TRANSPORT_SHM in sc.camera_ring): size, exposure, gain.
frame_t cameraFrameTemplate(const SimConfig& sc);
/// The observer view's frame: `camera`'s, inline, full image, `bytes_per_px` (1 grey, 3 BGR) allocated.
frame_t observerFrameTemplate(const frame_t& camera, int bytes_per_px);

/// Reserves truth_t's display-interval arrays for `binary_per_camera`
/// intervals (at most one ends per binary frame): no allocation per frame.
truth_t truthTemplate(int binary_per_camera);
/// The ground truth of camera frame `cam` (its seq, times, pattern and
/// projector corners), shown in state `st` at `g`, and the display
/// intervals that ended since the last exposure.
void fillTruth(truth_t& m, const frame_t& cam, const rig::FrameGeometry& g, const rig::ShownState& st,
               const rig::ExposureTruth& truth, const std::vector<rig::ShownInterval>& ended);

/// The virtual projector's status at exposure `frame` in state `st`, as a
/// DMD board reports its own (binary frame counter, the command in effect and
/// the binary frame it was first shown at): frame t is binary frame
/// t * binary_per_camera. TRACK shows F in even frames, so its sequence
/// starts at an even frame; INIT at the mode's first exposure.
projector_device_status_t deviceStatus(const rig::ShownState& st, int64_t frame, int binary_per_camera);

/// The run's start or end (run_t::STATE_*), with the whole config as YAML.
run_t runMessage(const SimConfig& sc, const Config& root, int8_t state, int64_t frames, cv::Size content);

}  // namespace stickies::rig_sim

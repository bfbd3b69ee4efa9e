#pragma once
// A small discrete simulator of the control loop, in projector pixels, for the
// controller's tests and docs/control.md. No images: the goal is the true
// surface corners plus Gaussian tracking noise, the plant draws exactly what
// it was commanded, L camera frames later.
//
//   frame s (time s, camera frames; 400 Hz):
//     shown(tau)  = c_j for the latest j with j + L <= tau   (initial quad before)
//     controller  : c_s = update(truth(s) + noise, shown(s), gap)
//     error(s)    = cornerRms(shown(s), truth(s))              (what the camera sees)
//     observer(s) = RMS over `substeps` instants tau in [s, s+1) of
//                   cornerRms(shown(tau), truth(tau))          (what a person sees)
//
// Targets follow the virtual rig's geometry (configs/rig.yaml): projector
// f = 1600 px, principal point (511.5, 383.5), a 120 mm square content area at
// 600 mm (320 px), moved like rig::Trajectory circular / shake / spin.
#include <cstdint>
#include <string>
#include <vector>

#include "control/corner_controller.h"
#include "geometry/quad.h"

namespace stickies::control {

/// ~camera px per projector px at the rig's geometry (for reporting only).
constexpr double kCameraPxPerProjectorPx = 0.45;

struct Target {
  enum class Kind { kStatic, kCircle, kShake, kSpin };
  Kind kind = Kind::kStatic;
  double frequency_hz = 4.0;
  double amplitude = 20.0;  ///< mm (circle radius, shake amplitude) or degrees (spin)
  double fps = 400.0;       ///< camera frames per second
  double focal_px = 1600.0, distance_mm = 600.0, half_size_mm = 60.0;
  Vec2 centre_px{511.5, 383.5};
  Vec2 static_offset_px{0.0, 0.0};  ///< added to every corner (static goals elsewhere)

  static Target still();
  static Target circle(double f_hz = 4.0, double radius_mm = 20.0);   ///< ~53 px at the rig
  static Target shake(double f_hz = 6.0, double amplitude_mm = 15.0); ///< ~40 px
  static Target spin(double f_hz = 4.0, double amplitude_deg = 30.0);
  /// True corners (projector px) at time t (camera frames).
  Quad at(double t_frames) const;
  std::string name() const;
};

struct PlantSimConfig {
  double latency_frames = 1.5;
  double noise_px = 0.9;       ///< goal noise, std per coordinate (projector px); 0.4 camera px
  uint64_t seed = 1;
  int frames = 4000;           ///< 10 s
  int warmup_frames = 200;     ///< not in the statistics
  int substeps = 6;            ///< observer samples per frame (6 = the binary frames)
  int drop_every = 0;          ///< > 0: every n-th frame is lost (the controller is not called)
  Vec2 initial_offset_px{0.0, 0.0};  ///< shown at start = truth(0) + this
  double diverged_px = 1000.0; ///< error beyond this (or non-finite): diverged, the run stops
};

struct SimStats {
  double p50 = 0, p95 = 0, max = 0;                 ///< camera-instant error, projector px
  double observer_p50 = 0, observer_p95 = 0;        ///< time-averaged error, projector px
  bool diverged = false;
  int frames = 0;       ///< frames in the statistics
  int held = 0;         ///< updates that returned kHeldNonFinite
  int clamped = 0;      ///< updates that returned kClamped
};

/// Per-frame record for plots (optional).
struct SimTrace {
  std::vector<double> t;        ///< frames
  std::vector<Vec2> truth0, goal0, shown0;  ///< corner 0 (TL)
  std::vector<double> error;    ///< camera-instant corner RMS, projector px
};

SimStats simulate(CornerController& controller, const Target& target, const PlantSimConfig& config,
                  SimTrace* trace = nullptr);

}  // namespace stickies::control

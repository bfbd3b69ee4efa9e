#pragma once
// Motion of the sheet (and, optionally, of the camera) over time, as an
// offset from the rest pose.
//
// Offset convention (the same for the CSV): translation (x right, y down,
// z away from the projector, mm, world axes) and rotation
// Rz(yaw) * Ry(pitch) * Rx(roll) (degrees, world axes) about the moving
// body's own centre: the sheet's centre, or the camera's centre of
// projection. Note that with these axes "spin about the vertical axis" is a
// pitch.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "rig/pose.h"

namespace stickies::rig {

struct PoseOffset {
  Vec3 translation_mm = Vec3::Zero();
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;

  Mat3 rotation() const { return rotationFromRpyDeg(roll_deg, pitch_deg, yaw_deg); }
  /// The pose of a body whose rest pose is `rest_body_to_world`, moved by
  /// this offset about its own origin: R = R_off R_rest, t = t_rest + d.
  RigidTransform applyTo(const RigidTransform& rest_body_to_world) const;
};

/// A CSV that cannot be used; the message names the file and, where there is
/// one, the line: "motion.csv:7: time 0.1 s does not increase".
class TrajectoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TimedPose {
  double t_s = 0.0;
  PoseOffset offset;
};

/// Parameters of the smooth random motion: every degree of freedom is a sum
/// of `components` sinusoids with frequencies drawn in
/// [max_frequency_hz / 20, max_frequency_hz], random phases and weights that
/// sum to the amplitude, so |offset| <= amplitude on every axis.
struct RandomMotionSpec {
  uint64_t seed = 1;
  int components = 6;
  double max_frequency_hz = 2.0;
  Vec3 amplitude_mm{15.0, 15.0, 10.0};  ///< x, y, z
  Vec3 amplitude_deg{10.0, 10.0, 10.0};  ///< roll, pitch, yaw
};

class Trajectory {
 public:
  enum class Kind { kStatic, kCircular, kShake, kSpin, kRandom, kSamples };

  Trajectory() = default;  ///< static
  static Trajectory still() { return {}; }
  /// Circle in the plane parallel to the image (x, y), centred on the rest
  /// pose: (r cos 2 pi f t, r sin 2 pi f t, 0).
  static Trajectory circular(double frequency_hz = 4.0, double radius_mm = 20.0);
  /// Vertical shake: y = A sin 2 pi f t.
  static Trajectory shake(double frequency_hz = 6.0, double amplitude_mm = 15.0);
  /// Spin about the vertical (y) axis: pitch = A sin 2 pi f t.
  static Trajectory spin(double frequency_hz = 4.0, double amplitude_deg = 30.0);
  static Trajectory smoothRandom(const RandomMotionSpec& spec);
  /// Timed offsets, linearly interpolated (angles too), clamped outside the
  /// time range. Times must be finite and strictly increasing, at least one
  /// sample; throws TrajectoryError otherwise.
  static Trajectory fromSamples(std::vector<TimedPose> samples, const std::string& name = "<samples>");
  /// Reads a CSV with the header exactly
  ///   t_s,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg
  /// and one timed pose per line (blank lines are skipped, a trailing CR is
  /// ignored). Missing or empty file, wrong header, wrong cell count,
  /// non-numeric or non-finite cells, non-increasing times: TrajectoryError
  /// naming the file and the line.
  static Trajectory fromCsv(const std::string& path);

  PoseOffset at(double t_s) const;
  Kind kind() const { return kind_; }
  const std::vector<TimedPose>& samples() const { return samples_; }

 private:
  struct Sinusoid {
    double amplitude, frequency_hz, phase_rad;
  };
  Kind kind_ = Kind::kStatic;
  double frequency_hz_ = 0.0, amplitude_ = 0.0;
  std::vector<Sinusoid> random_[6];  // x, y, z (mm), roll, pitch, yaw (deg)
  std::vector<TimedPose> samples_;
};

}  // namespace stickies::rig

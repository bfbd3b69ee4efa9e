#include "rig/trajectory.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "rig/random.h"

#include "util/config.h"

namespace stickies::rig {
namespace {

using stickies::formatNumber;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr const char* kCsvHeader = "t_s,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg";

double lerp(double a, double b, double w) { return a + (b - a) * w; }

PoseOffset lerp(const PoseOffset& a, const PoseOffset& b, double w) {
  PoseOffset o;
  o.translation_mm = a.translation_mm + (b.translation_mm - a.translation_mm) * w;
  o.roll_deg = lerp(a.roll_deg, b.roll_deg, w);
  o.pitch_deg = lerp(a.pitch_deg, b.pitch_deg, w);
  o.yaw_deg = lerp(a.yaw_deg, b.yaw_deg, w);
  return o;
}

std::string trimCr(std::string s) {
  if (!s.empty() && s.back() == '\r') s.pop_back();
  return s;
}

bool blank(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c == ' ' || c == '\t'; });
}

}  // namespace

RigidTransform PoseOffset::applyTo(const RigidTransform& rest) const {
  return RigidTransform{rotation() * rest.R, rest.t + translation_mm};
}

Trajectory Trajectory::circular(double frequency_hz, double radius_mm) {
  Trajectory t;
  t.kind_ = Kind::kCircular;
  t.frequency_hz_ = frequency_hz;
  t.amplitude_ = radius_mm;
  return t;
}

Trajectory Trajectory::shake(double frequency_hz, double amplitude_mm) {
  Trajectory t = circular(frequency_hz, amplitude_mm);
  t.kind_ = Kind::kShake;
  return t;
}

Trajectory Trajectory::spin(double frequency_hz, double amplitude_deg) {
  Trajectory t = circular(frequency_hz, amplitude_deg);
  t.kind_ = Kind::kSpin;
  return t;
}

Trajectory Trajectory::smoothRandom(const RandomMotionSpec& spec) {
  Trajectory t;
  t.kind_ = Kind::kRandom;
  Xoshiro256 rng(spec.seed);
  const int n = std::max(1, spec.components);
  for (int dof = 0; dof < 6; ++dof) {
    const double amplitude = dof < 3 ? spec.amplitude_mm[dof] : spec.amplitude_deg[dof - 3];
    std::vector<Sinusoid>& s = t.random_[dof];
    double weight_sum = 0.0;
    for (int k = 0; k < n; ++k) {
      Sinusoid c;
      c.amplitude = rng.uniform(0.5, 1.0);
      c.frequency_hz = rng.uniform(spec.max_frequency_hz / 20.0, spec.max_frequency_hz);
      c.phase_rad = rng.uniform(0.0, kTwoPi);
      weight_sum += c.amplitude;
      s.push_back(c);
    }
    // Weights sum to the amplitude: the bound |offset| <= amplitude holds.
    for (Sinusoid& c : s) c.amplitude *= amplitude / weight_sum;
  }
  return t;
}

Trajectory Trajectory::fromSamples(std::vector<TimedPose> samples, const std::string& name) {
  if (samples.empty()) throw TrajectoryError(name + ": no poses");
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i].t_s)) throw TrajectoryError(name + ": sample " + std::to_string(i) + ": time is not finite");
    if (i > 0 && !(samples[i].t_s > samples[i - 1].t_s))
      throw TrajectoryError(name + ": sample " + std::to_string(i) + ": time does not increase");
  }
  Trajectory t;
  t.kind_ = Kind::kSamples;
  t.samples_ = std::move(samples);
  return t;
}

Trajectory Trajectory::fromCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TrajectoryError(path + ": cannot open the file");
  std::string line;
  if (!std::getline(in, line)) throw TrajectoryError(path + ": the file is empty (expected the header " + kCsvHeader + ")");
  if (trimCr(line) != kCsvHeader)
    throw TrajectoryError(path + ":1: wrong header '" + trimCr(line) + "', expected '" + kCsvHeader + "'");
  std::vector<TimedPose> samples;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    line = trimCr(line);
    if (blank(line)) continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    double v[7];
    size_t pos = 0;
    for (int c = 0; c < 7; ++c) {
      const size_t end = std::min(line.find(',', pos), line.size());
      if (pos > line.size() || (c < 6 && end == line.size()))
        throw TrajectoryError(where + "expected 7 comma-separated cells, got " + std::to_string(c + 1));
      std::string cell = line.substr(pos, end - pos);
      // Tolerate spaces around a number ("0.5, 1.0"), nothing else.
      const size_t b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t");
      cell = b == std::string::npos ? std::string() : cell.substr(b, e - b + 1);
      const char* first = cell.data();
      const char* last = cell.data() + cell.size();
      if (!cell.empty() && *first == '+') ++first;  // from_chars rejects a leading '+'
      const auto [ptr, ec] = std::from_chars(first, last, v[c]);
      if (cell.empty() || ec != std::errc() || ptr != last)
        throw TrajectoryError(where + "cell " + std::to_string(c + 1) + " '" + cell + "' is not a number");
      if (!std::isfinite(v[c])) throw TrajectoryError(where + "cell " + std::to_string(c + 1) + " '" + cell + "' is not finite");
      pos = end + 1;
    }
    if (pos <= line.size()) throw TrajectoryError(where + "expected 7 comma-separated cells, got more");
    if (!samples.empty() && !(v[0] > samples.back().t_s))
      throw TrajectoryError(where + "time " + formatNumber(v[0]) + " s does not increase (previous " +
                            formatNumber(samples.back().t_s) + " s)");
    TimedPose p;
    p.t_s = v[0];
    p.offset.translation_mm = Vec3(v[1], v[2], v[3]);
    p.offset.roll_deg = v[4];
    p.offset.pitch_deg = v[5];
    p.offset.yaw_deg = v[6];
    samples.push_back(p);
  }
  if (samples.empty()) throw TrajectoryError(path + ": no poses after the header");
  return fromSamples(std::move(samples), path);
}

PoseOffset Trajectory::at(double t_s) const {
  PoseOffset o;
  const double phase = kTwoPi * frequency_hz_ * t_s;
  switch (kind_) {
    case Kind::kStatic: break;
    case Kind::kCircular: o.translation_mm = Vec3(amplitude_ * std::cos(phase), amplitude_ * std::sin(phase), 0.0); break;
    case Kind::kShake: o.translation_mm.y() = amplitude_ * std::sin(phase); break;
    case Kind::kSpin: o.pitch_deg = amplitude_ * std::sin(phase); break;
    case Kind::kRandom: {
      double v[6];
      for (int dof = 0; dof < 6; ++dof) {
        v[dof] = 0.0;
        for (const Sinusoid& s : random_[dof]) v[dof] += s.amplitude * std::sin(kTwoPi * s.frequency_hz * t_s + s.phase_rad);
      }
      o.translation_mm = Vec3(v[0], v[1], v[2]);
      o.roll_deg = v[3];
      o.pitch_deg = v[4];
      o.yaw_deg = v[5];
      break;
    }
    case Kind::kSamples: {
      if (t_s <= samples_.front().t_s) return samples_.front().offset;
      if (t_s >= samples_.back().t_s) return samples_.back().offset;
      const auto it = std::upper_bound(samples_.begin(), samples_.end(), t_s,
                                       [](double t, const TimedPose& p) { return t < p.t_s; });
      const TimedPose& b = *it;
      const TimedPose& a = *(it - 1);
      return lerp(a.offset, b.offset, (t_s - a.t_s) / (b.t_s - a.t_s));
    }
  }
  return o;
}

}  // namespace stickies::rig

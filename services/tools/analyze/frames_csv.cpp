#include "frames_csv.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "frame_metrics.h"

namespace stickies::analyze {

namespace {

void put(std::ostream& out, const MetricValue& v) {
  if (const int64_t* i = std::get_if<int64_t>(&v)) {
    out << *i;
    return;
  }
  const double x = std::get<double>(v);
  if (!std::isfinite(x)) {
    out << "nan";
    return;
  }
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  out << b;
}

}  // namespace

void writeFramesCsv(const std::filesystem::path& file, const RunRecords& r,
                    const std::vector<std::pair<int64_t, FrameClass>>& frames) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  const auto& metrics = frameMetrics();
  for (size_t i = 0; i < metrics.size(); ++i) out << (i ? "," : "") << metrics[i].column;
  out << '\n';
  for (const auto& [seq, cls] : frames) {
    const FrameRecord& f = r.frames.at(seq);
    const FrameContext c{seq, f, cls, shownAt(r, f)};
    for (size_t i = 0; i < metrics.size(); ++i) {
      if (i) out << ',';
      put(out, metrics[i].value(c));
    }
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace stickies::analyze

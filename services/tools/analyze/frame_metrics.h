#pragma once
// The per-frame metrics: one table that is both the columns of frames.csv
// (in its order) and the summaries of report.json. A new metric is one row
// of the table in frame_metrics.cpp: its column, unit, where its summary
// goes in report.json (if anywhere) and how to compute it from a frame.
//
// A value that cannot be computed for a frame is NaN: "nan" in frames.csv,
// left out of the summary. Summaries are over the tracking-phase frames,
// with the one percentile convention of util/stats.h.
#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "frame_class.h"
#include "records.h"
#include "util/stats.h"

namespace stickies::analyze {

/// What a metric reads for one frame of the run.
struct FrameContext {
  int64_t seq;
  const FrameRecord& record;
  const FrameClass& cls;
  const ShownRecord* shown;  ///< the display interval of the command this exposure saw; nullptr if unknown
};

/// A real (frames.csv "%.6g", NaN = "nan") or an integer (seq, utime, flag, pattern).
using MetricValue = std::variant<double, int64_t>;

/// Which summary of the metric report.json holds.
enum class Summary : uint8_t {
  kNone,     ///< frames.csv only
  kError,    ///< {n, mean, p50, p95, max}: alignment and tracking errors, px
  kLatency,  ///< {n, p50, p99, max}: latencies, ms
};

struct FrameMetric {
  const char* column;      ///< frames.csv header
  const char* unit;        ///< px, ms, s, us, flag (0/1), id
  Summary summary;         ///< kNone: not in report.json
  const char* report_key;  ///< JSON pointer of the summary in report.json ("" with kNone)
  MetricValue (*value)(const FrameContext&);
};

/// Every metric, in frames.csv column order.
const std::vector<FrameMetric>& frameMetrics();

/// The summary of every metric with one, over the tracking-phase frames;
/// keyed by column.
std::map<std::string, stats::Summary> summarizeMetrics(const RunRecords& r,
                                                        const std::vector<std::pair<int64_t, FrameClass>>& frames);

}  // namespace stickies::analyze

#pragma once
// frames.csv: one row per frame of the run (seq order), one column per
// metric of frame_metrics.h, in the table's order. Reals are printed with
// "%.6g" ("nan" when unknown), integers as they are.
#include <filesystem>
#include <utility>
#include <vector>

#include "frame_class.h"
#include "records.h"

namespace stickies::analyze {

/// Throws std::runtime_error when the file cannot be written.
void writeFramesCsv(const std::filesystem::path& file, const RunRecords& r,
                    const std::vector<std::pair<int64_t, FrameClass>>& frames);

}  // namespace stickies::analyze

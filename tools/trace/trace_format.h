// Output of `glint trace`: annotated source for people, JSON for tools.
#pragma once

#include <string>
#include <vector>

#include "interp/program.h"
#include "tools/trace/trace_report.h"

namespace glint {

// `pixel` is null for a vertex trace.
std::string format_trace_text(const PixelSummary* pixel, const std::vector<TraceReport>& reports);
std::string format_trace_json(const PixelSummary* pixel, const std::vector<TraceReport>& reports);

// A value as text: 0.5, (0.1, 0.2, 0.3), matrices as [(column 0), (column 1), …].
std::string value_text(const NamedValue& value);

}  // namespace glint

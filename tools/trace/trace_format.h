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

// How many digits a float is written with: six significant ones, as
// `glint trace` and `glint debug` print them, or the fewest that read back
// as the same float (what the DAP server shows, so an editor holds the bits
// the shader computed).
enum class Digits : uint8_t { Six, Exact };

// A value as text: 0.5, (0.1, 0.2, 0.3), matrices as [(column 0), (column 1), …].
std::string value_text(const NamedValue& value, Digits digits = Digits::Six);
// One scalar as value_text writes it.
std::string number_text(Scalar scalar, ScalarKind kind, Digits digits = Digits::Six);

}  // namespace glint

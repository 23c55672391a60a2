// glint check's findings, whatever found them (static checks, the dynamic
// checker on the scene or on a stress case), and their text and JSON forms.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "frontend/static_checks.h"
#include "interp/dynamic_checks.h"
#include "tools/invocation/invocation.h"

namespace glint {

struct CheckFinding {
  std::string kind;
  // Severity: an error when the scene as given reaches undefined behaviour or
  // a non-finite value, a note for a precision finding, else a warning.
  bool error = false;
  bool note = false;    // only when !error
  std::string file;
  uint32_t line = 0, column = 0;
  std::string source_line;  // the student's line `line`, as written; "" when unknown
  std::string expression;   // the operation as the student wrote it (`1.0 - VH`); "" when unknown
  Stage stage = Stage::Vertex;
  bool has_stage = true;    // false for what the draw says of the scene (kind "draw")
  uint64_t count = 0;   // invocations that hit it; 0 for a static finding
  std::string example;  // one invocation, with the operand values
  std::string message;
  std::string hint;
  std::string scenario;  // the stress case it appeared in; "" for the scene as given
  std::vector<std::string> more_scenarios;  // the other stress cases that reached the same finding
  // The example's invocation, when a dynamic check names one.
  struct Invocation {
    bool known = false;
    Stage stage = Stage::Fragment;
    size_t mesh = 0;
    ImagePixel pixel;       // fragment
    uint32_t triangle = 0;  // fragment
    uint32_t vertex = 0;    // vertex
  } invocation;
  std::string command;  // `glint debug …` that opens the example; empty when none can
  // Amplification: the line's largest relative condition number; fp32-departure: its worst ulps.
  double measure = 0.0;
};

// Whether a finding belongs to the precision report's table of statements
// (amplification, fp32-departure) rather than the list of findings.
bool is_statement_measure(const CheckFinding& finding);

CheckFinding from_static(const StaticFinding& finding);
// `program` is the one the checker watched: it names the file.
CheckFinding from_dynamic(const DynamicFinding& finding, const Program& program, const std::string& scenario);

// Reads a dynamic finding's operation out of its source line (which must be
// set) into `expression`, and words the hint with the student's operands:
// "max(4.0 * NL * NV, 1e-4)" for the divisor of that division.
void name_expression(CheckFinding& finding);

// Drops a static "read-before-write" where the dynamic check saw the same
// line, and repeated findings (same kind, file, line, stage, scenario; for
// what the draw says, the same message). A finding of several stress cases
// is kept once, in the first case (or the scene as given) that reached it,
// listing the others in `more_scenarios`.
void merge_duplicates(std::vector<CheckFinding>& findings);

// The extra sections a run may add to the report.
struct CheckExtras {
  nlohmann::json precision = nullptr;  // --precision-report rows
  // --precision-report: per line, from the fp64 shadow of the scene and of
  // each stress case, how much it amplifies input error and where fp32
  // first departs from fp64; ordered by kind, file and line.
  std::vector<CheckFinding> statements;
  uint32_t ulps_threshold = 16;
  std::vector<std::string> explain;    // --explain lines
  nlohmann::json explain_json = nullptr;
  std::vector<std::string> notes;      // what the run could not do (shown in text, "notes" in JSON)
};

// One finding as text: "file:line:col: error: [kind] message", the source
// line with a caret under the column (as compile errors show it), then the
// stage, the example, the command that opens it and the hint.
std::string format_finding(const CheckFinding& finding);

// "error", "warning" or "note".
const char* severity_name(const CheckFinding& finding);

// "no findings", "1 error", "2 warnings", "1 error, 2 warnings, 1 note": the one spelling of a tally.
std::string findings_count_text(size_t errors, size_t warnings, size_t notes = 0);

// The report. `colour` paints the severities for a terminal; `quiet` keeps
// only the findings that decide the exit code (errors, and warnings when
// `strict`), without notes (the report's and the findings') and tally.
struct TextOptions {
  bool colour = false;
  bool quiet = false;
  bool strict = false;
};
std::string format_text(const std::vector<CheckFinding>& findings, const CheckExtras& extras,
                        const TextOptions& options = {});
nlohmann::json format_json(const std::vector<CheckFinding>& findings, const CheckExtras& extras);

// 0 when clean, 1 on errors (and on warnings when `strict`); notes never fail.
int exit_code_for(const std::vector<CheckFinding>& findings, bool strict);

}  // namespace glint

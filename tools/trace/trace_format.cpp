// Text and JSON output of `glint trace`.
//
// JSON SCHEMA ("schema": "glint-trace/2"). Stable: fields are only ever added.
// Floats are printed so that reading them back as float gives the very bits
// glint computed. NaN and the infinities, which JSON cannot spell, are the
// strings "NaN", "Infinity" and "-Infinity" (what JavaScript's Number()
// reads back); null is a value the invocation has not assigned yet (a
// local before its first assignment), never a number. (glint-trace/1 wrote
// NaN and infinities as null.)
//
//   {
//     "schema": "glint-trace/2",
//     "stage": "fragment" | "vertex",
//     "pixel": {                        // --pixel only
//       "x", "y",                       // image coordinates, origin top left (as in the PNG)
//       "gl_x", "gl_y",                 // GL window coordinates, origin bottom left
//       "width", "height",
//       "visible_layer": int | null,    // the history entry the image shows; null: background
//       "framebuffer": [r, g, b, a],    // render()'s colour there, clamped, before 8-bit quantization
//       "history": [ {                  // every fragment that touched the pixel, in draw order
//         "layer", "mesh", "mesh_name", "triangle", "depth",
//         "shaded", "depth_passed", "discarded", "written", "color": [r, g, b, a] } ]
//     },
//     "traces": [ TRACE, … ]            // one per traced invocation (several with --layer all)
//     …and the fields of the first TRACE repeated at the top level, for the common single case.
//   }
//
//   TRACE = {
//     "stage", "mesh", "mesh_name",
//     "layer", "triangle",                                   // fragment
//     "barycentric": {"screen": [3], "perspective": [3]},    // fragment
//     "vertices": [ {"vertex": int, "command": string} ×3 ], // fragment: its triangle's vertex invocations
//     "vertex": int,                                         // vertex
//     "inputs": [VALUE],        // varyings and built-ins read (fragment), attributes (vertex)
//     "steps": [ {
//       "index": int, "file": string, "line": int, "column": int,
//       "source": string,                        // the student's line
//       "call_stack": [ {"function", "line", "column"} ],  // inlined calls, outermost first, with call sites
//       "loop_iterations": [int],                // 1-based, outermost loop first
//       "branches": [ {"line", "column", "taken": "then" | "else"} ],
//       "values": [VALUE],                       // variables written, their value after the statement
//       "temporaries": [ {"line", "column", "value"} ],  // unnamed intermediate results
//       "discarded": bool, "returned": bool } ],
//     "outputs": { NAME: value, … },    // fragment: "gl_FragColor" (4 floats); vertex: "gl_Position" and varyings;
//                                       // a discarded fragment has none
//     "discarded": bool,
//     "discarded_at": {"line", "column"},  // where it was discarded, when it was
//     "note": string                    // present when there is no trace, saying why
//   }
//   VALUE = {"name": string, "value": v}, v: number | bool | [numbers] (vector) | [[column], …] (matrix)
#include "runtime/json_number.h"
#include "tools/trace/trace_format.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "tools/trace/assignments.h"

namespace glint {

namespace {

using nlohmann::json;

// Non-finite floats as runtime/json_number.h spells them; null is a value
// the invocation has not assigned.
json number_json(Scalar scalar, ScalarKind kind) {
  if (kind == ScalarKind::Bool) return scalar.i != 0;
  if (kind == ScalarKind::Int) return scalar.i;
  return float_json(scalar.f);
}

bool component_assigned(const NamedValue& value, size_t k) { return value.assigned.empty() || value.assigned[k] != 0; }

bool nothing_assigned(const NamedValue& value) {
  if (value.assigned.empty()) return false;
  for (uint8_t assigned : value.assigned) {
    if (assigned) return false;
  }
  return true;
}

// Components per column and columns of a leaf value.
void shape(const NamedValue& value, size_t& rows, size_t& columns) {
  rows = std::max<size_t>(1, value.type.vector_size);
  columns = value.type.is_matrix() ? value.type.matrix_columns : 1;
  if (rows * columns != value.values.size()) {
    rows = value.values.size();
    columns = 1;
  }
}

json value_json(const NamedValue& value) {
  size_t rows, columns;
  shape(value, rows, columns);
  if (nothing_assigned(value)) return nullptr;
  if (value.values.size() == 1) return number_json(value.values[0], value.kinds[0]);
  json result = json::array();
  for (size_t column = 0; column < columns; ++column) {
    json part = json::array();
    for (size_t row = 0; row < rows; ++row) {
      const size_t k = column * rows + row;
      part.push_back(component_assigned(value, k) ? number_json(value.values[k], value.kinds[k]) : json());
    }
    if (columns == 1) return part;
    result.push_back(part);
  }
  return result;
}

json named_json(const NamedValue& value) { return json{{"name", value.name}, {"value", value_json(value)}}; }

json floats_json(const float* values, int count) {
  json list = json::array();
  for (int i = 0; i < count; ++i) list.push_back(number_json(Scalar{values[i]}, ScalarKind::Float));
  return list;
}

std::string floats_text(const float* values, int count) {
  std::string text = "(";
  for (int i = 0; i < count; ++i) {
    if (i > 0) text += ", ";
    text += number_text(Scalar{values[i]}, ScalarKind::Float);
  }
  return text + ")";
}

const char* file_name(const Program& program, const SourceLocation& where) {
  return where.file < program.files.size() ? program.files[where.file].c_str() : "?";
}

// The student's line `where.line` of the file it names, without its newline.
std::string source_line(const TraceReport& report, const SourceLocation& where) {
  const std::string file = file_name(*report.program, where);
  for (const ShaderSource* source : report.sources) {
    if (source == nullptr || source->file != file || where.line < source->first_line) continue;
    size_t skip = where.line - source->first_line, start = 0;
    while (skip > 0 && start != std::string::npos) {
      start = source->text.find('\n', start);
      if (start != std::string::npos) ++start;
      --skip;
    }
    // A page's two blocks share its file name; the line belongs to the block that reaches it.
    if (start == std::string::npos || start >= source->text.size()) continue;
    std::string line = source->text.substr(start, source->text.find('\n', start) - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
  }
  return "";
}

SourceLocation location_of_pc(const Program& program, uint32_t pc) {
  const uint32_t index = pc < program.code.size() ? program.code[pc].location : 0;
  return index < program.locations.size() ? program.locations[index] : SourceLocation{};
}

json step_json(const TraceReport& report, const TraceStep& step, size_t index, const std::vector<Scalar>& after,
               const Assignments& assignments) {
  const Program& program = *report.program;
  json object{{"index", index},
              {"file", file_name(program, step.where)},
              {"line", step.where.line},
              {"column", step.where.column},
              {"source", source_line(report, step.where)}};
  json calls = json::array();
  for (uint32_t call : call_chain(program, step.where.call)) {
    const InlineCall& inline_call = program.calls[call];
    calls.push_back(json{{"function", inline_call.display_name},
                         {"line", inline_call.call_site.line},
                         {"column", inline_call.call_site.column}});
  }
  object["call_stack"] = calls;
  object["loop_iterations"] = step.loop_iterations;
  json branches = json::array();
  for (const TraceBranch& branch : step.branches) {
    const SourceLocation where = location_of_pc(program, branch.pc);
    branches.push_back(
        json{{"line", where.line}, {"column", where.column}, {"taken", branch.took_then ? "then" : "else"}});
  }
  object["branches"] = branches;
  json values = json::array(), temporaries = json::array();
  for (NamedValue value : step_values(program, step, after, true)) {
    if (!value.name.empty()) {
      assignments.mark(value, value.first_register);
      values.push_back(named_json(value));
    } else {
      temporaries.push_back(
          json{{"line", value.expression.line}, {"column", value.expression.column}, {"value", value_json(value)}});
    }
  }
  object["values"] = values;
  object["temporaries"] = temporaries;
  object["discarded"] = step.discarded;
  object["returned"] = step.returned;
  return object;
}

json report_json(const TraceReport& report) {
  const bool fragment = report.stage == Stage::Fragment;
  json object{{"stage", fragment ? "fragment" : "vertex"}, {"mesh", report.mesh}, {"mesh_name", report.mesh_name}};
  if (fragment) {
    object["layer"] = report.layer;
    object["primitive"] = primitive_name(report.primitive);
    object["triangle"] = report.triangle;
    if (report.primitive == PrimitiveKind::Triangles)
      object["barycentric"] = json{{"screen", floats_json(report.screen_barycentric, 3)},
                                   {"perspective", floats_json(report.perspective_barycentric, 3)}};
    json corners = json::array();
    for (const CornerVertex& corner : report.corners) {
      corners.push_back(json{{"vertex", corner.vertex}, {"command", corner.command}});
    }
    object["vertices"] = corners;
  } else {
    object["vertex"] = report.vertex;
  }
  json inputs = json::array();
  for (const NamedValue& input : report.inputs) inputs.push_back(named_json(input));
  object["inputs"] = inputs;
  json steps = json::array();
  if (report.trace != nullptr && report.program != nullptr) {
    std::vector<Scalar> registers = report.trace->initial;
    Assignments assignments(*report.program);
    for (size_t i = 0; i < report.trace->steps.size(); ++i) {
      const TraceStep& step = report.trace->steps[i];
      apply_step(step, registers);
      assignments.apply(step);
      steps.push_back(step_json(report, step, i, registers, assignments));
    }
  }
  object["steps"] = steps;
  json outputs = json::object();
  for (const NamedValue& output : report.outputs) outputs[output.name] = value_json(output);
  object["outputs"] = outputs;
  object["discarded"] = report.discarded;
  if (report.discarded && report.discarded_at.line != 0) {
    object["discarded_at"] = json{{"line", report.discarded_at.line}, {"column", report.discarded_at.column}};
  }
  if (!report.note.empty()) object["note"] = report.note;
  return object;
}

std::string history_line(const HistoryEntry& entry, size_t layer, bool visible) {
  std::string text = "  layer " + std::to_string(layer) + ": mesh " + std::to_string(entry.mesh);
  if (!entry.mesh_name.empty()) text += " '" + entry.mesh_name + "'";
  text += std::string(", ") + primitive_name(entry.primitive) + " " + std::to_string(entry.triangle) + ", depth " +
          number_text(Scalar{entry.depth}, ScalarKind::Float);
  if (!entry.depth_passed) {
    text += ", failed the depth test";
  } else if (!entry.shaded) {
    text += ", not shaded";
  } else if (entry.discarded) {
    text += ", discarded";
  } else {
    text += ", colour " + floats_text(entry.color, 4);
  }
  if (entry.written) text += visible ? ", written (visible)" : ", written, covered later";
  return text + "\n";
}

std::string report_text(const TraceReport& report) {
  const bool fragment = report.stage == Stage::Fragment;
  std::string text;
  std::string mesh = "mesh " + std::to_string(report.mesh) + (report.mesh_name.empty() ? "" : " '" + report.mesh_name + "'");
  if (fragment) {
    text += "\nlayer " + std::to_string(report.layer) + ": " + mesh + ", " + primitive_name(report.primitive) + " " +
            std::to_string(report.triangle) + "\n";
    if (report.primitive == PrimitiveKind::Triangles) {
      text += "  barycentric weights, screen:      " + floats_text(report.screen_barycentric, 3) + "\n";
      text += "  barycentric weights, perspective: " + floats_text(report.perspective_barycentric, 3) + "\n";
    }
    for (size_t k = 0; k < report.corners.size(); ++k) {
      text += "  vertex " + std::to_string(k) + " = vertex " + std::to_string(report.corners[k].vertex) +
              ": " + report.corners[k].command + "\n";
    }
  } else {
    text += "\nvertex " + std::to_string(report.vertex) + " of " + mesh + "\n";
  }
  text += fragment ? "  inputs:\n" : "  attributes:\n";
  for (const NamedValue& input : report.inputs) text += "    " + input.name + " = " + value_text(input) + "\n";
  if (!report.note.empty()) text += "  " + report.note + "\n";

  if (report.trace != nullptr && report.program != nullptr) {
    const Program& program = *report.program;
    text += std::string("\n") + stage_name(program.stage) + " shader, step by step:\n";
    std::vector<Scalar> registers = report.trace->initial;
    Assignments assignments(program);
    uint32_t shown_file = 0xffffffffu;
    for (const TraceStep& step : report.trace->steps) {
      apply_step(step, registers);
      assignments.apply(step);
      if (step.where.file != shown_file) {
        text += "  -- " + std::string(file_name(program, step.where)) + "\n";
        shown_file = step.where.file;
      }
      char place[32];
      std::snprintf(place, sizeof place, "%5u:%-3u| ", step.where.line, step.where.column);
      text += place + source_line(report, step.where);
      std::string context;
      for (uint32_t call : call_chain(program, step.where.call)) {
        const InlineCall& inline_call = program.calls[call];
        context += " in " + inline_call.display_name + " (called at " + std::to_string(inline_call.call_site.line) +
                   ":" + std::to_string(inline_call.call_site.column) + ")";
      }
      for (size_t i = 0; i < step.loop_iterations.size(); ++i) {
        context += (i == 0 ? " iteration " : ".") + std::to_string(step.loop_iterations[i]);
      }
      if (!context.empty()) text += "    //" + context;
      text += "\n";
      const std::string indent = "           ";
      for (const TraceBranch& branch : step.branches) {
        text += indent + "-> " + (branch.took_then ? "then" : "else") + " branch\n";
      }
      for (NamedValue value : step_values(program, step, registers, false)) {
        assignments.mark(value, value.first_register);
        text += indent + value.name + " = " + value_text(value) + "\n";
      }
      if (step.discarded) text += indent + "discard: the fragment is dropped\n";
      if (step.returned) text += indent + "return\n";
    }
  }
  text += "  outputs:\n";
  for (const NamedValue& output : report.outputs) text += "    " + output.name + " = " + value_text(output) + "\n";
  if (report.discarded) {
    text += "    none: discarded" +
            (report.discarded_at.line != 0 ? " at line " + std::to_string(report.discarded_at.line) : std::string()) +
            "\n";
  }
  return text;
}

}  // namespace

std::string number_text(Scalar scalar, ScalarKind kind, Digits digits) {
  if (kind == ScalarKind::Bool) return scalar.i != 0 ? "true" : "false";
  if (kind == ScalarKind::Int) return std::to_string(scalar.i);
  char text[32];
  if (digits == Digits::Exact && std::isfinite(scalar.f)) {
    // std::to_chars without a precision writes the shortest text that reads back as the same float.
    const std::to_chars_result written = std::to_chars(text, text + sizeof text, scalar.f);
    return std::string(text, written.ptr);
  }
  std::snprintf(text, sizeof text, "%.6g", static_cast<double>(scalar.f));
  return text;
}

std::string value_text(const NamedValue& value, Digits digits) {
  size_t rows, columns;
  shape(value, rows, columns);
  if (nothing_assigned(value)) return "<not yet assigned>";
  if (value.values.size() == 1) return number_text(value.values[0], value.kinds[0], digits);
  std::string text = columns > 1 ? "[" : "";
  for (size_t column = 0; column < columns; ++column) {
    if (column > 0) text += ", ";
    text += "(";
    for (size_t row = 0; row < rows; ++row) {
      const size_t k = column * rows + row;
      if (row > 0) text += ", ";
      text += component_assigned(value, k) ? number_text(value.values[k], value.kinds[k], digits) : "<unassigned>";
    }
    text += ")";
  }
  return columns > 1 ? text + "]" : text;
}

std::string format_trace_text(const PixelSummary* pixel, const std::vector<TraceReport>& reports) {
  std::string text;
  if (pixel != nullptr) {
    text += "pixel (" + std::to_string(pixel->x) + ", " + std::to_string(pixel->y) + ") of " +
            std::to_string(pixel->width) + "x" + std::to_string(pixel->height) +
            " (image coordinates, origin top left; GL window x " + std::to_string(pixel->gl_x) + ", y " +
            std::to_string(pixel->gl_y) + "): " + std::to_string(pixel->history.size()) +
            (pixel->history.size() == 1 ? " fragment" : " fragments") + "\n";
    for (size_t i = 0; i < pixel->history.size(); ++i) {
      text += history_line(pixel->history[i], i, static_cast<int>(i) == pixel->visible);
    }
    text += "  image colour " + floats_text(pixel->framebuffer, 4) +
            (pixel->visible < 0 ? " (the background)\n" : "\n");
  }
  for (const TraceReport& report : reports) text += report_text(report);
  return text;
}

std::string format_trace_json(const PixelSummary* pixel, const std::vector<TraceReport>& reports) {
  json document{{"schema", "glint-trace/2"}};
  document["stage"] = pixel != nullptr ? "fragment" : "vertex";
  if (pixel != nullptr) {
    json history = json::array();
    for (size_t i = 0; i < pixel->history.size(); ++i) {
      const HistoryEntry& entry = pixel->history[i];
      history.push_back(json{{"layer", i},
                             {"mesh", entry.mesh},
                             {"mesh_name", entry.mesh_name},
                             {"primitive", primitive_name(entry.primitive)},
                             {"triangle", entry.triangle},
                             {"depth", number_json(Scalar{entry.depth}, ScalarKind::Float)},
                             {"shaded", entry.shaded},
                             {"depth_passed", entry.depth_passed},
                             {"discarded", entry.discarded},
                             {"written", entry.written},
                             {"color", floats_json(entry.color, 4)}});
    }
    document["pixel"] = json{{"x", pixel->x},
                             {"y", pixel->y},
                             {"gl_x", pixel->gl_x},
                             {"gl_y", pixel->gl_y},
                             {"width", pixel->width},
                             {"height", pixel->height},
                             {"visible_layer", pixel->visible < 0 ? json(nullptr) : json(pixel->visible)},
                             {"framebuffer", floats_json(pixel->framebuffer, 4)},
                             {"history", history}};
  }
  json traces = json::array();
  for (const TraceReport& report : reports) traces.push_back(report_json(report));
  if (!traces.empty()) {
    for (auto& [key, value] : traces[0].items()) document[key] = value;
  } else {
    document["steps"] = json::array();
    document["outputs"] = json::object();
  }
  document["traces"] = traces;
  return document.dump(1) + "\n";
}

}  // namespace glint

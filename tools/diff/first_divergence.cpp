#include "tools/diff/first_divergence.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <tuple>

#include "tools/scene/reference_input.h"
#include "frontend/probe_rewrite.h"
#include "interp/trace.h"

namespace glint {

namespace {

float scalar_as_float(const Scalar& value, ScalarKind kind) {
  switch (kind) {
    case ScalarKind::Int: return static_cast<float>(value.i);
    case ScalarKind::Bool: return value.i != 0 ? 1.0f : 0.0f;
    case ScalarKind::Float: break;
  }
  return value.f;
}

// vec4(NAME, 0.0, …): what the probe stores for a scalar or vector.
std::string capture_expression(const std::string& name, int components) {
  std::string expression = "vec4((" + name + ")";
  for (int c = components; c < 4; ++c) expression += ", 0.0";
  return expression + ")";
}

// One candidate per vector, or per column of a matrix.
void add_leaf_candidates(const Program& program, const std::string& name, const Type& type, uint32_t first_register,
                         const std::vector<Scalar>& registers, ProbeCandidate base,
                         std::vector<ProbeCandidate>& out) {
  const int rows = std::max<int>(1, type.vector_size);
  const int columns = type.is_matrix() ? type.matrix_columns : 1;
  for (int column = 0; column < columns; ++column) {
    ProbeCandidate candidate = base;
    candidate.name = type.is_matrix() ? name + "[" + std::to_string(column) + "]" : name;
    candidate.components = rows;
    candidate.capture = capture_expression(candidate.name, rows);
    for (int row = 0; row < rows && row < 4; ++row) {
      const uint32_t reg = first_register + static_cast<uint32_t>(column * rows + row);
      if (reg < registers.size()) candidate.glint[row] = scalar_as_float(registers[reg], program.register_kinds[reg]);
    }
    out.push_back(std::move(candidate));
  }
}

bool is_probeable_type(const Type& type) {
  return !type.is_array() && (type.base == Type::Base::Float || type.base == Type::Base::Int ||
                              type.base == Type::Base::Bool);
}

// Is `ancestor` an enclosing inline call of `call` (and not `call` itself)?
bool encloses(const Program& program, uint32_t ancestor, uint32_t call) {
  for (int guard = 0; call != 0 && call < program.calls.size() && guard < 1 << 16; ++guard) {
    call = program.calls[call].parent;
    if (call == ancestor) return true;
  }
  return false;
}

const CompiledMaterial* material_of(const LoadedScene& loaded, size_t mesh) {
  for (const auto& compiled : loaded.materials)
    if (compiled->material == loaded.scene.meshes[mesh].material.get()) return compiled.get();
  return nullptr;
}

// The statements' candidates from a recorded trace: each variable each
// execution of a statement wrote, valued as that execution left it, in the
// order the executions ended.
std::vector<ProbeCandidate> statement_candidates(const Program& program, const ShaderSource& source,
                                                 const Trace& trace) {
  const std::vector<TraceStep>& steps = trace.steps;
  // Registers after each step, and where each step's statement ends: the
  // step before the next statement of its own call or of an enclosing one.
  std::vector<std::vector<Scalar>> after(steps.size());
  std::vector<size_t> end(steps.size(), steps.empty() ? 0 : steps.size() - 1);
  std::vector<size_t> open;
  std::vector<Scalar> registers = trace.initial;
  // Which execution of its statement each step is, counted as the probe's
  // store counts them: every time control passes the statement's text.
  std::vector<uint32_t> execution(steps.size(), 0);
  std::map<std::tuple<uint32_t, uint32_t, uint32_t>, uint32_t> executions;  // (file, line, column)
  for (size_t k = 0; k < steps.size(); ++k) {
    while (!open.empty() && !encloses(program, steps[open.back()].where.call, steps[k].where.call)) {
      end[open.back()] = k - 1;
      open.pop_back();
    }
    open.push_back(k);
    apply_step(steps[k], registers);
    after[k] = registers;
    const SourceLocation& where = steps[k].where;
    execution[k] = ++executions[std::make_tuple(where.file, where.line, where.column)];
  }

  struct Found {
    size_t end_step, order;
    ProbeCandidate base;
    std::string name;
    Type type;
    uint32_t first_register;
  };
  std::map<std::pair<size_t, std::string>, Found> found;  // (statement's step, name)
  std::map<uint32_t, size_t> last_step_of_call;
  size_t order = 0;
  for (size_t k = 0; k < steps.size(); ++k) {
    last_step_of_call[steps[k].where.call] = k;
    for (const TraceWrite& write : steps[k].writes) {
      if (write.pc >= program.code.size()) continue;
      const uint32_t location = program.code[write.pc].location;
      const uint32_t call = location < program.locations.size() ? program.locations[location].call : 0;
      const auto owner_found = last_step_of_call.find(call);
      if (owner_found == last_step_of_call.end()) continue;  // e.g. arguments copied before the callee's first statement
      const size_t owner = owner_found->second;
      std::string name;
      Type type;
      uint32_t first_register = 0;
      if (!name_register(program, write.reg, write.pc, name, type, first_register)) continue;
      if (!is_probeable_type(type)) continue;
      const SourceLocation where = steps[owner].where;
      if (where.file >= program.files.size() || program.files[where.file] != source.file) continue;
      if (where.line < source.first_line) continue;
      const auto key = std::make_pair(owner, name);
      if (found.count(key) != 0) continue;  // the same execution wrote it again
      ProbeCandidate base;
      base.where = where;
      base.text_line = where.line - source.first_line + 1;
      base.text_column = base.text_line == 1 ? where.column - (source.first_column - 1) : where.column;
      base.execution = execution[owner];
      found[key] = Found{end[owner], order++, base, name, type, first_register};
    }
  }
  std::vector<const Found*> ordered;
  for (const auto& [key, candidate] : found) ordered.push_back(&candidate);
  std::sort(ordered.begin(), ordered.end(), [](const Found* a, const Found* b) {
    return std::tie(a->end_step, a->order) < std::tie(b->end_step, b->order);
  });
  std::vector<ProbeCandidate> candidates;
  for (const Found* candidate : ordered) {
    ProbeCandidate base = candidate->base;
    base.executions = executions[std::make_tuple(base.where.file, base.where.line, base.where.column)];
    add_leaf_candidates(program, candidate->name, candidate->type, candidate->first_register,
                        after[candidate->end_step], base, candidates);
  }
  return candidates;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

}  // namespace

TracedPixel trace_pixel_candidates(const LoadedScene& loaded, const SceneOptions& scene, ImagePixel at,
                                   const std::optional<ExecutionOptions>& execution) {
  const PixelFragments probed = probe_pixel(loaded, scene, at);
  if (probed.render.error.failed()) throw UsageError(format_execution_error(probed.render.error, loaded));
  TracedPixel pixel;
  if (probed.visible < 0) return pixel;
  const ProbedFragment& fragment = probed.fragments[static_cast<size_t>(probed.visible)];
  pixel.mesh = fragment.mesh;
  pixel.material = material_of(loaded, fragment.mesh);
  pixel.program = loaded.programs[fragment.mesh].fragment;
  if (pixel.material == nullptr || pixel.program == nullptr || fragment.start_registers.empty()) return pixel;
  pixel.shaded = true;

  const Program& program = *pixel.program;
  FragmentReplay replay(fragment, program);
  TraceRecorder recorder(replay.executor(), fragment.lane);
  const ExecutionError error = replay.run(&recorder, execution ? &*execution : nullptr);
  if (error.failed()) throw UsageError("the traced fragment shader stopped: " + error.message);
  const Trace& trace = recorder.trace();

  // Inputs are read at main's start, so they need no statement.
  ProbeCandidate input;
  for (const Variable& varying : program.varyings)
    if (varying.first_register != kNoRegister && is_probeable_type(varying.type))
      add_leaf_candidates(program, varying.name, varying.type, varying.first_register, trace.initial, input,
                          pixel.inputs);
  if (program.builtins.frag_coord != kNoRegister) {
    Type vec4;
    vec4.base = Type::Base::Float;
    vec4.vector_size = 4;
    add_leaf_candidates(program, "gl_FragCoord", vec4, program.builtins.frag_coord, trace.initial, input,
                        pixel.inputs);
  }
  pixel.statements = statement_candidates(program, pixel.material->sources.fragment, trace);
  return pixel;
}

std::vector<float> driver_probe_value(FloatReferenceDriver& driver, const LoadedScene& loaded,
                                      const SceneOptions& scene, const TracedPixel& pixel,
                                      const ProbeCandidate& candidate, int x, int y) {
  if (find_version_directive(pixel.material->sources.fragment.text).version >= 300)
    throw ProbeRewriteError("probing supports GLSL ES 1.00 shaders only (this one is #version 300 es)");
  ProbePoint point;
  point.line = candidate.text_line;
  point.column = candidate.text_column;
  point.capture = candidate.capture;
  point.execution = candidate.execution;
  point.output = pixel.program->builtins.frag_data != kNoRegister ? "gl_FragData[0]" : "gl_FragColor";
  const std::string rewritten = rewrite_for_probe(pixel.material->sources.fragment.text, point);

  std::vector<std::string> warnings;
  ReferenceInput input = make_reference_input(loaded, scene.width, scene.height, false, warnings);
  ReferenceMesh* chosen = nullptr;
  for (size_t i = 0; i < input.mesh_indices.size(); ++i)
    if (input.mesh_indices[i] == pixel.mesh) chosen = &input.scene.meshes[i];
  if (chosen == nullptr) throw ReferenceError("the pixel's mesh is not drawn by the driver");
  // The mesh alone, opaque and writing colour: its front fragment is the one
  // glint shows, and the probe's value must reach the target unblended.
  Mesh alone = *chosen->mesh;
  auto material = std::make_shared<Material>(*alone.material);
  material->transparent = false;
  material->color_write = true;
  alone.material = material;
  ReferenceMesh probed = *chosen;
  probed.mesh = &alone;
  probed.fragment_source =
      reference_shader_text(pixel.material->prelude_fragment + kProbeDeclaration, rewritten, Stage::Fragment);
  ReferenceScene drawn = input.scene;
  drawn.meshes = {probed};
  drawn.capture_vertex_outputs = false;
  const ReferenceFloatFrame frame = driver.draw(drawn);
  if (!frame.covered[static_cast<size_t>(y) * frame.width + x])
    throw ReferenceError("the driver drew nothing at the pixel with the probe");
  const float* value = frame.pixel(x, y);
  return std::vector<float>(value, value + candidate.components);
}

FirstDivergenceResult find_first_divergence(const LoadedScene& loaded, const SceneOptions& scene,
                                            const std::string& driver_name, const FrameComparison& frame,
                                            const FirstDivergenceOptions& options) {
  FirstDivergenceResult result;
  std::optional<ExecutionOptions> execution;
  if (!options.float_model.empty()) {
    execution = loaded.render_options(scene).execution;
    execution->float_model = options.float_model == "fp64"           ? FloatModel::Fp64
                             : options.float_model == "mediump-fp16" ? FloatModel::MediumpAsFp16
                                                                     : FloatModel::Fp32;
  }
  const ShadingStatistics& shading = frame.shading.both;
  if (!options.pixel.empty()) {
    const ImagePixel chosen = parse_image_pixel(options.pixel, scene, "--divergence-pixel");
    result.x = chosen.x;
    result.y = chosen.y;
  } else if (shading.max_difference == 0 || shading.worst_x < 0) {
    const bool coverage_differs = frame.coverage.only_glint + frame.coverage.only_reference > 0;
    result.status = coverage_differs ? "no_shading_difference" : "images_agree";
    result.message = coverage_differs ? "no pixel both sides cover differs in colour; only coverage differs"
                                      : "the images agree: there is no divergence to follow";
    return result;
  } else {
    result.x = shading.worst_x;
    result.y = shading.worst_y;
  }

  TracedPixel pixel;
  try {
    pixel = trace_pixel_candidates(loaded, scene, ImagePixel{result.x, result.y}, execution);
  } catch (const UsageError& error) {
    result.status = "failed";
    result.message = error.what();
    return result;
  }
  result.mesh = pixel.mesh;
  if (!pixel.shaded) {
    result.status = "not_shaded";
    result.message = "glint shows no shaded fragment at the pixel; the difference is coverage, not shading";
    return result;
  }
  const ShaderSource& source = pixel.material->sources.fragment;
  result.file = source.file;
  result.first_line = source.first_line;
  result.source_lines = split_lines(source.text);

  std::unique_ptr<FloatReferenceDriver> driver;
  try {
    driver = make_float_reference_driver(driver_name);
  } catch (const std::exception& error) {
    result.status = "failed";
    result.message = std::string("no float target from ") + driver_name + ": " + error.what();
    return result;
  }
  int probes = 0;
  const auto probe = [&](const ProbeCandidate& candidate) -> std::optional<std::vector<float>> {
    ++probes;
    try {
      return driver_probe_value(*driver, loaded, scene, pixel, candidate, result.x, result.y);
    } catch (const std::exception& error) {
      result.skipped.push_back(candidate.name + " at line " + std::to_string(candidate.where.line) + ": " +
                               error.what());
      return std::nullopt;
    }
  };

  for (const ProbeCandidate& input : pixel.inputs) {
    std::optional<std::vector<float>> theirs = probe(input);
    result.inputs.push_back({input, theirs.value_or(std::vector<float>{})});
    result.inputs_agree.push_back(theirs &&
                                  values_agree(std::vector<float>(input.glint, input.glint + input.components),
                                               *theirs, static_cast<size_t>(input.components), options.tolerance));
  }

  std::vector<std::optional<std::vector<float>>> driver_values(pixel.statements.size());
  const ValueSource ours = [&](size_t index) -> std::optional<std::vector<float>> {
    const ProbeCandidate& candidate = pixel.statements[index];
    return std::vector<float>(candidate.glint, candidate.glint + candidate.components);
  };
  const ValueSource theirs = [&](size_t index) {
    driver_values[index] = probe(pixel.statements[index]);
    return driver_values[index];
  };
  const DivergenceSearchResult search = search_first_divergence(pixel.statements.size(), ours, theirs,
                                                                options.tolerance, options.linear_probes);
  result.statements = pixel.statements.size();
  result.probes = probes;
  result.exhaustive = search.exhaustive;

  std::string inputs_note;
  for (size_t i = 0; i < result.inputs.size(); ++i)
    if (!result.inputs_agree[i] && !result.inputs[i].driver.empty())
      inputs_note += (inputs_note.empty() ? "" : ", ") + result.inputs[i].candidate.name;
  if (!inputs_note.empty()) inputs_note = "; the shader's inputs already differ: " + inputs_note;

  if (search.first_divergent < 0) {
    result.status = "shader_agrees";
    result.message = "every probed value of the fragment shader agrees with the driver; the difference comes from "
                     "outside the probed statements" + inputs_note;
    return result;
  }
  const size_t found = static_cast<size_t>(search.first_divergent);
  result.status = "found";
  result.divergent = DivergenceValue{pixel.statements[found], driver_values[found].value_or(std::vector<float>{})};
  if (search.last_agreeing >= 0) {
    const size_t previous = static_cast<size_t>(search.last_agreeing);
    result.previous =
        DivergenceValue{pixel.statements[previous], driver_values[previous].value_or(std::vector<float>{})};
  }
  const ProbeCandidate& statement = result.divergent->candidate;
  result.message = "'" + statement.name + "' departs from the driver at " + source.file + ":" +
                   std::to_string(statement.where.line) + ":" + std::to_string(statement.where.column) + inputs_note;
  return result;
}

}  // namespace glint

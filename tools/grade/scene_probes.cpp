#include "tools/grade/scene_probes.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

namespace glint::grade {

namespace {

constexpr size_t kMaxFragmentSamples = 6000;

struct Watched {
  uint32_t first_register = kNoRegister;
  uint32_t components = 0;
};

// The registers of every float varying component the fragment shader reads.
std::vector<uint32_t> fragment_inputs(const Program& program) {
  std::vector<uint32_t> registers;
  for (const Variable& varying : program.varyings)
    if (varying.first_register != kNoRegister && varying.type.base == Type::Base::Float)
      for (uint32_t c = 0; c < varying.type.register_count(); ++c) registers.push_back(varying.first_register + c);
  return registers;
}

// Where in `program` the first call of the request's function starts its
// body, and the registers to read there.
bool locate_call(const Program& program, const CaptureRequest& request, uint32_t& body_pc, uint32_t& call_line,
                 std::vector<Watched>& watched) {
  if (request.function.empty()) {
    // Main's own variables, read when main has run (the last of each name declared).
    body_pc = kNoRegister;
    for (const std::string& name : request.main_locals) {
      Watched found;
      for (const LocalVariable& local : program.locals)
        if (local.call == 0 && !local.is_parameter && local.variable.name == name) {
          found.first_register = local.variable.first_register;
          found.components = local.variable.type.register_count();
          call_line = local.variable.declared.line;
        }
      watched.push_back(found);
    }
    return true;
  }
  uint32_t call = 0;
  uint32_t begin_pc = 0;
  bool found = false;
  for (uint32_t pc = 0; pc < program.code.size() && !found; ++pc) {
    const Instruction& instruction = program.code[pc];
    if (instruction.op != Op::CallBegin) continue;
    const uint32_t index = static_cast<uint32_t>(instruction.imm);
    if (index < program.calls.size() && program.calls[index].display_name == request.function) {
      call = index;
      begin_pc = pc;
      found = true;
    }
  }
  if (!found) return false;
  call_line = program.calls[call].call_site.line;
  std::set<uint32_t> parameter_registers;
  for (const LocalVariable& local : program.locals)
    if (local.call == call && local.is_parameter && local.variable.first_register != kNoRegister)
      for (uint32_t r = 0; r < local.variable.type.register_count(); ++r)
        parameter_registers.insert(local.variable.first_register + r);
  // The copies into the parameters come first; the body starts after them.
  body_pc = begin_pc + 1;
  while (body_pc < program.code.size() && parameter_registers.count(program.code[body_pc].dst) &&
         op_group(program.code[body_pc].op) != OpGroup::Control)
    ++body_pc;
  auto find_local = [&](const std::string& name, uint32_t owner, bool parameter) {
    Watched result;
    for (const LocalVariable& local : program.locals) {
      if (local.call != owner || local.variable.name != name || local.is_parameter != parameter) continue;
      if (!parameter && !(local.first_pc <= body_pc && body_pc <= local.end_pc)) continue;
      result.first_register = local.variable.first_register;
      result.components = local.variable.type.register_count();
    }
    return result;
  };
  for (const std::string& name : request.parameters) watched.push_back(find_local(name, call, true));
  for (const std::string& name : request.main_locals) watched.push_back(find_local(name, 0, false));
  return true;
}

class ProbeObserver : public RenderObserver {
 public:
  ProbeObserver(const Program& program, const CaptureRequest* request, bool sample_fragments, ProbedDraw& result,
                int height)
      : program_(program), sample_fragments_(sample_fragments), result_(result), height_(height) {
    if (request != nullptr && request->stage == program.stage)
      capturing_ = locate_call(program, *request, body_pc_, result.capture.call_line, watched_);
    if (capturing_) result.capture.found = true;
    if (sample_fragments_ && program.stage == Stage::Fragment) inputs_ = fragment_inputs(program);
  }

  void begin_batch(const InvocationBatch& batch) override {
    batch_ = batch;
    captured_ = 0;
  }

  void before_instruction(uint32_t pc, LaneMask active) override {
    if (!capturing_ || pc != body_pc_) return;
    // (With no function to watch, end_batch reads main's variables through here, at pc kNoRegister.)
    const LaneMask lanes = active & batch_.real_lanes & ~captured_;
    if (lanes == 0) return;
    captured_ |= lanes;
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      if (!(lanes & (LaneMask{1} << lane))) continue;
      const uint32_t key = key_of(lane);
      if (result_.capture.values.contains(key)) continue;
      float* values = result_.capture.values.add(key);
      for (const Watched& watched : watched_)
        for (uint32_t c = 0; c < watched.components; ++c)
          *values++ = watched.first_register == kNoRegister ? std::nanf("")
                                                            : batch_.executor->lanes(watched.first_register + c)[lane].f;
    }
  }

  void after_instruction(uint32_t, LaneMask) override {}

  void end_batch(const InvocationBatch& batch, LaneMask finished) override {
    if (capturing_ && body_pc_ == kNoRegister) {
      before_instruction(kNoRegister, finished);
      captured_ = 0;
    }
    if (!sample_fragments_ || program_.stage != Stage::Fragment) return;
    const uint32_t color = program_.builtins.frag_color != kNoRegister ? program_.builtins.frag_color
                                                                       : program_.builtins.frag_data;
    if (color == kNoRegister) return;
    FragmentSamples& samples = result_.fragments;
    for (int lane = 0; lane < kBatchLanes && samples.colors.size() < kMaxFragmentSamples; ++lane) {
      if (!(finished & (LaneMask{1} << lane))) continue;
      // Every other fragment, so the samples spread over the whole object.
      if (((batch.x[lane] + batch.y[lane]) & 1) != 0) continue;
      for (uint32_t reg : inputs_) samples.inputs.push_back(batch.executor->lanes(reg)[lane].f);
      samples.colors.emplace_back(batch.executor->lanes(color)[lane].f, batch.executor->lanes(color + 1)[lane].f,
                                  batch.executor->lanes(color + 2)[lane].f);
    }
  }

 private:
  uint32_t key_of(int lane) const {
    if (program_.stage == Stage::Vertex) return batch_.vertex[lane];
    const int row = height_ - 1 - batch_.y[lane];  // GL's bottom-up rows to the image's top-down ones
    return static_cast<uint32_t>(row * result_.capture.width + batch_.x[lane]);
  }

  const Program& program_;
  bool sample_fragments_;
  ProbedDraw& result_;
  int height_;
  bool capturing_ = false;
  uint32_t body_pc_ = 0;
  std::vector<Watched> watched_;
  std::vector<uint32_t> inputs_;
  InvocationBatch batch_;
  LaneMask captured_ = 0;
};

}  // namespace

float* CapturedValues::add(uint32_t key) {
  if (key >= slot_of_.size()) slot_of_.resize(std::max<size_t>(size_t(key) + 1, slot_of_.size() * 2), -1);
  slot_of_[key] = static_cast<int32_t>(keys_.size());
  keys_.push_back(key);
  data_.resize(data_.size() + stride_);
  return data_.data() + data_.size() - stride_;
}

void CapturedValues::reserve(size_t keys) {
  if (keys > slot_of_.size()) slot_of_.resize(keys, -1);
  keys_.reserve(keys);
  data_.reserve(keys * stride_);
}

std::vector<uint32_t> CapturedValues::keys() const {
  std::vector<uint32_t> sorted = keys_;
  std::sort(sorted.begin(), sorted.end());
  return sorted;
}

uint32_t CallCapture::offset_of(const std::string& name) const {
  uint32_t offset = 0;
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return sizes[i] != 0 ? offset : kNotRead;
    offset += sizes[i];
  }
  return kNotRead;
}

const float* CallCapture::find(const float* values, const std::string& name) const {
  const uint32_t offset = offset_of(name);
  return offset != kNotRead ? values + offset : nullptr;
}

ProbedDraw probed_draw(const CompiledPair& programs, const ShaderPair& sources, const SceneSpec& scene,
                       const Limits& limits, const FloatUniforms& uniforms, const CaptureRequest* request,
                       bool sample_fragments) {
  ProbedDraw result;
  result.capture.width = limits.width;
  if (request != nullptr) {
    result.capture.stage = request->stage;
    const Program& program = request->stage == Stage::Vertex ? programs.vertex : programs.fragment;
    std::vector<Watched> watched;
    uint32_t body_pc = 0, line = 0;
    if (locate_call(program, *request, body_pc, line, watched)) {
      std::vector<std::string> names = request->parameters;
      names.insert(names.end(), request->main_locals.begin(), request->main_locals.end());
      for (size_t i = 0; i < names.size(); ++i) {
        result.capture.names.push_back(names[i]);
        result.capture.sizes.push_back(watched[i].components);
      }
      uint32_t stride = 0;
      for (uint32_t size : result.capture.sizes) stride += size;
      result.capture.values.set_stride(stride);
      // A fragment's key is its pixel, below width x height; a vertex's may pass it, and the values then grow.
      result.capture.values.reserve(size_t(limits.width) * size_t(limits.height));
    }
  }
  if (sample_fragments) result.fragments.input_count = fragment_inputs(programs.fragment).size();
  std::vector<std::unique_ptr<ProbeObserver>> observers;
  RenderObserverFactory factory = [&](size_t, Stage stage, size_t) -> RenderObserver* {
    const Program& program = stage == Stage::Vertex ? programs.vertex : programs.fragment;
    observers.push_back(std::make_unique<ProbeObserver>(program, request, sample_fragments, result, limits.height));
    return observers.back().get();
  };
  result.drawn = draw_programs(programs, sources, scene, limits, uniforms, factory);
  return result;
}

double colour_nonlinearity(const FragmentSamples& samples) {
  const size_t count = samples.colors.size();
  if (count < 20) return -1;
  const size_t inputs = samples.input_count + 1;  // and a constant
  double worst = 0;
  bool varies = false;
  for (int channel = 0; channel < 3; ++channel) {
    double mean = 0;
    for (const glm::dvec3& color : samples.colors) mean += color[channel];
    mean /= double(count);
    double deviation = 0;
    for (const glm::dvec3& color : samples.colors) deviation += (color[channel] - mean) * (color[channel] - mean);
    deviation = std::sqrt(deviation / double(count));
    if (deviation < 2e-3) continue;
    varies = true;
    // Normal equations of the affine fit, slightly damped so repeated inputs do not make them singular.
    std::vector<double> matrix(inputs * inputs, 0.0), right(inputs, 0.0);
    for (size_t s = 0; s < count; ++s) {
      const float* sample = samples.inputs.data() + s * samples.input_count;
      std::vector<double> row(sample, sample + samples.input_count);
      row.push_back(1.0);
      for (size_t i = 0; i < inputs; ++i) {
        right[i] += row[i] * samples.colors[s][channel];
        for (size_t j = 0; j < inputs; ++j) matrix[i * inputs + j] += row[i] * row[j];
      }
    }
    for (size_t i = 0; i < inputs; ++i) matrix[i * inputs + i] += 1e-9 * double(count);
    std::vector<double> solution = right;
    std::vector<double> work = matrix;
    for (size_t column = 0; column < inputs; ++column) {
      size_t pivot = column;
      for (size_t row = column + 1; row < inputs; ++row)
        if (std::abs(work[row * inputs + column]) > std::abs(work[pivot * inputs + column])) pivot = row;
      for (size_t j = 0; j < inputs; ++j) std::swap(work[column * inputs + j], work[pivot * inputs + j]);
      std::swap(solution[column], solution[pivot]);
      const double diagonal = work[column * inputs + column];
      if (std::abs(diagonal) < 1e-300) continue;
      for (size_t row = 0; row < inputs; ++row) {
        if (row == column) continue;
        const double factor = work[row * inputs + column] / diagonal;
        for (size_t j = 0; j < inputs; ++j) work[row * inputs + j] -= factor * work[column * inputs + j];
        solution[row] -= factor * solution[column];
      }
    }
    for (size_t i = 0; i < inputs; ++i)
      solution[i] = std::abs(work[i * inputs + i]) < 1e-300 ? 0.0 : solution[i] / work[i * inputs + i];
    double residual = 0;
    for (size_t s = 0; s < count; ++s) {
      double value = solution[inputs - 1];
      for (size_t i = 0; i + 1 < inputs; ++i) value += solution[i] * samples.inputs[s * samples.input_count + i];
      residual += (value - samples.colors[s][channel]) * (value - samples.colors[s][channel]);
    }
    worst = std::max(worst, std::sqrt(residual / double(count)) / deviation);
  }
  return varies ? worst : -1;
}

}  // namespace glint::grade

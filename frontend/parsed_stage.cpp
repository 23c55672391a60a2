#include "frontend/parsed_stage.h"

#include <mutex>
#include <vector>

#include <glslang/Include/PoolAlloc.h>
#include <glslang/Include/intermediate.h>
#include <glslang/MachineIndependent/localintermediate.h>
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>

#include "frontend/prelude.h"
#include "interp/kept_list.h"

namespace glint {

ParsedStage::ParsedStage(const std::string& text, Stage stage, const MaterialOptions& options) : text_(text) {
  static std::once_flag once;
  std::call_once(once, [] { glslang::InitializeProcess(); });
  const int version = find_version_directive(text_).version;
  prelude_ = prelude_text(stage, options);
  const EShLanguage language = stage == Stage::Vertex ? EShLangVertex : EShLangFragment;
  shader_ = std::make_unique<glslang::TShader>(language);
  std::vector<const char*> strings;
  std::vector<int> lengths;
  if (!prelude_.empty() && version != 0) {
    // #version must come first, so the prelude goes in the preamble; GLSL
    // ES 3.00 has no attribute/varying, mapped as three.js does for WebGL 2.
    if (version >= 300)
      preamble_ = stage == Stage::Vertex ? "#define attribute in\n#define varying out\n" : "#define varying in\n";
    preamble_ += prelude_;
    shader_->setPreamble(preamble_.c_str());
  } else if (!prelude_.empty()) {
    strings.push_back(prelude_.c_str());
    lengths.push_back(static_cast<int>(prelude_.size()));
    student_string_ = 1;
  }
  strings.push_back(text_.c_str());
  lengths.push_back(static_cast<int>(text_.size()));
  shader_->setStringsWithLengths(strings.data(), lengths.data(), static_cast<int>(strings.size()));
  shader_->setEnvInput(glslang::EShSourceGlsl, language, glslang::EShClientNone, 100);
  // WebGL 1 without WEBGL_draw_buffers has one draw buffer.
  TBuiltInResource resources = *GetDefaultResources();
  resources.maxDrawBuffers = 1;
  ok_ = shader_->parse(&resources, 100, ENoProfile, false, false, EShMsgDefault);
  glslang::TIntermediate* intermediate = shader_->getIntermediate();
  if (intermediate != nullptr) root_ = intermediate->getTreeRoot();
}

ParsedStage::~ParsedStage() = default;

std::string ParsedStage::log() const { return shader_ ? shader_->getInfoLog() : ""; }

WalkPool::WalkPool()
    : pool_(std::make_unique<glslang::TPoolAllocator>()), previous_(&glslang::GetThreadPoolAllocator()) {
  glslang::SetThreadPoolAllocator(pool_.get());
}

WalkPool::~WalkPool() { glslang::SetThreadPoolAllocator(previous_); }

namespace {

struct ParseKey {
  std::string text, prelude;
  Stage stage = Stage::Vertex;

  bool operator==(const ParseKey& other) const {
    return stage == other.stage && text == other.text && prelude == other.prelude;
  }
};

// A submission's ten or so shaders, each under a prelude or two.
constexpr size_t kKeptParses = 16;

}  // namespace

std::shared_ptr<const ParsedStage> shared_parse(const std::string& text, Stage stage, const MaterialOptions& options) {
  static std::mutex mutex;
  static KeptList<ParseKey, std::shared_ptr<const ParsedStage>> kept(kKeptParses);
  // The prelude is what the options change in the parse, so it is the key, not the options.
  ParseKey key{text, prelude_text(stage, options), stage};
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (const std::shared_ptr<const ParsedStage>* parsed = kept.find(key)) return *parsed;
  }
  auto parsed = std::make_shared<const ParsedStage>(text, stage, options);
  std::lock_guard<std::mutex> lock(mutex);
  kept.keep(std::move(key), parsed);
  return parsed;
}

}  // namespace glint

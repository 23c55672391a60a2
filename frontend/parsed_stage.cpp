#include "frontend/parsed_stage.h"

#include <mutex>
#include <vector>

#include <glslang/Include/intermediate.h>
#include <glslang/MachineIndependent/localintermediate.h>
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>

#include "frontend/prelude.h"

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

}  // namespace glint

// One stage parsed by glslang: for the compile, which links and lowers it,
// and for the walks over its AST that need no lowering (the WebGL
// limitations, the list of a shader's functions). The three.js prelude is
// its own string, so the student's lines stay their own.
// The walks only read the AST, so one parse serves every walk of the same text.
#pragma once

#include <memory>
#include <string>

#include "frontend/frontend.h"

class TIntermNode;

namespace glslang {
class TPoolAllocator;
class TShader;
}

namespace glint {

class ParsedStage {
 public:
  // Parses `text` (the student's, already rewritten as the caller needs) as
  // ES 100, or 300 es when its #version says so.
  ParsedStage(const std::string& text, Stage stage, const MaterialOptions& options);
  ~ParsedStage();
  ParsedStage(const ParsedStage&) = delete;
  ParsedStage& operator=(const ParsedStage&) = delete;

  // Whether glslang parsed and checked the text without an error.
  bool ok() const { return ok_; }
  // The AST's root, nullptr when there is none. After an error it holds
  // what glslang had read up to it (all of it when the error was not one of syntax).
  TIntermNode* root() const { return root_; }
  // glslang's string index of the student's text (1 after the prelude).
  int student_string() const { return student_string_; }
  // glslang's info log, for a caller that explains why root() is null.
  std::string log() const;
  // The prelude put before the student's text ("" for a raw shader).
  const std::string& prelude() const { return prelude_; }
  // The glslang shader, for the owner that links it. Linking drops uncalled
  // functions from the AST, so a shared parse is never linked.
  glslang::TShader& shader() { return *shader_; }

 private:
  std::string text_, preamble_, prelude_;
  std::unique_ptr<glslang::TShader> shader_;
  TIntermNode* root_ = nullptr;
  bool ok_ = false;
  int student_string_ = 0;
};

// While it lives, the strings glslang makes during a walk (a sampler's or a
// callee's name) come from a pool of its own. glslang otherwise takes them
// from the pool of the shader this thread parsed last, which a shared parse
// may have outlived; and two threads may walk one shared parse at once.
class WalkPool {
 public:
  WalkPool();
  ~WalkPool();
  WalkPool(const WalkPool&) = delete;
  WalkPool& operator=(const WalkPool&) = delete;

 private:
  std::unique_ptr<glslang::TPoolAllocator> pool_;
  glslang::TPoolAllocator* previous_;
};

// A ParsedStage of `text`, shared with every caller that asked for the same
// text, stage and prelude since: grading lists a shader's functions and
// checks its WebGL limits several times over, and each parse costs as much
// as a small frame. The last few are kept, matched by their whole text.
// Walk it under a WalkPool.
std::shared_ptr<const ParsedStage> shared_parse(const std::string& text, Stage stage, const MaterialOptions& options);

}  // namespace glint

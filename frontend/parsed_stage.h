// One stage parsed by glslang for the walks over its AST that need no
// lowering (the WebGL limitations, the list of a shader's functions): the
// three.js prelude is its own string, so the student's lines stay their own.
#pragma once

#include <memory>
#include <string>

#include "frontend/frontend.h"

class TIntermNode;

namespace glslang {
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

 private:
  std::string text_, preamble_, prelude_;
  std::unique_ptr<glslang::TShader> shader_;
  TIntermNode* root_ = nullptr;
  bool ok_ = false;
  int student_string_ = 0;
};

}  // namespace glint

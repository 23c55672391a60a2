// GLSL ES 1.00 Appendix A §4 (control flow) and §5 (indexing), which WebGL
// requires of every shader (WebGL 1.0 §6.13 "GLSL Constructs"): loops are
// for-loops over one index with constant bounds, and arrays, vectors and
// matrices are indexed by constant-index-expressions (constants and loop
// indices), except uniforms in the vertex shader. glslang can enforce these
// too, but stops at the first one; this walk reports every one.
#include <map>
#include <set>
#include <string>
#include <vector>

#include <glslang/Include/intermediate.h>

#include "frontend/diagnostics.h"
#include "frontend/parsed_stage.h"
#include "frontend/static_checks.h"

namespace glint {

namespace {

using glslang::TIntermAggregate;
using glslang::TIntermBinary;
using glslang::TIntermLoop;
using ::TIntermNode;
using glslang::TIntermSymbol;
using glslang::TIntermTyped;
using glslang::TIntermUnary;
using glslang::TVisit;

bool is_relational(glslang::TOperator op) {
  return op == glslang::EOpLessThan || op == glslang::EOpGreaterThan || op == glslang::EOpLessThanEqual ||
         op == glslang::EOpGreaterThanEqual || op == glslang::EOpEqual || op == glslang::EOpNotEqual;
}

bool is_assignment(glslang::TOperator op) {
  return op == glslang::EOpAssign || op == glslang::EOpAddAssign || op == glslang::EOpSubAssign ||
         op == glslang::EOpMulAssign || op == glslang::EOpDivAssign || op == glslang::EOpVectorTimesScalarAssign ||
         op == glslang::EOpMatrixTimesScalarAssign || op == glslang::EOpVectorTimesMatrixAssign ||
         op == glslang::EOpMatrixTimesMatrixAssign;
}

bool is_increment(glslang::TOperator op) {
  return op == glslang::EOpPostIncrement || op == glslang::EOpPostDecrement || op == glslang::EOpPreIncrement ||
         op == glslang::EOpPreDecrement;
}

bool is_constant(TIntermTyped* node) {
  return node != nullptr && (node->getAsConstantUnion() != nullptr || node->getQualifier().storage == glslang::EvqConst);
}

// The symbol an l-value expression names (through swizzles and indexing).
TIntermSymbol* base_symbol(TIntermTyped* node) {
  while (node != nullptr) {
    if (TIntermSymbol* symbol = node->getAsSymbolNode()) return symbol;
    TIntermBinary* binary = node->getAsBinaryNode();
    if (binary == nullptr) return nullptr;
    node = binary->getLeft();
  }
  return nullptr;
}

// True when every name in the expression is a constant or one of `indices`.
class ConstantIndexTest : public glslang::TIntermTraverser {
 public:
  explicit ConstantIndexTest(const std::set<long long>& indices) : indices_(indices) {}
  bool constant = true;
  void visitSymbol(TIntermSymbol* symbol) override {
    if (symbol->getQualifier().storage != glslang::EvqConst && indices_.count(symbol->getId()) == 0) constant = false;
  }
  bool visitAggregate(TVisit, TIntermAggregate* node) override {
    if (node->getOp() == glslang::EOpFunctionCall) constant = false;
    return constant;
  }

 private:
  const std::set<long long>& indices_;
};

class LimitationWalk : public glslang::TIntermTraverser {
 public:
  LimitationWalk(const ShaderSource& source, Stage stage, int student_string)
      : glslang::TIntermTraverser(true, false, true), source_(source), stage_(stage), student_string_(student_string) {}

  std::vector<StaticFinding> findings;

  bool visitAggregate(TVisit visit, TIntermAggregate* node) override {
    // A for-loop is a sequence (init, loop) in glslang's tree.
    if (visit == glslang::EvPreVisit && node->getOp() == glslang::EOpSequence) {
      glslang::TIntermSequence& children = node->getSequence();
      for (size_t i = 0; i < children.size(); ++i) {
        TIntermLoop* loop = children[i]->getAsLoopNode();
        if (loop != nullptr && i > 0) loop_init_[loop] = children[i - 1];
      }
    }
    return true;
  }

  bool visitLoop(TVisit visit, TIntermLoop* loop) override {
    if (visit == glslang::EvPostVisit) {
      if (!index_stack_.empty() && index_stack_.back().first == loop) {
        indices_.erase(index_stack_.back().second);
        index_stack_.pop_back();
      }
      return true;
    }
    if (!in_student(loop->getLoc())) return true;
    const std::string keyword = keyword_at(loop->getLoc());
    if (keyword == "while" || keyword == "do" || !loop->testFirst()) {
      add("webgl-while-loop", loop->testFirst() ? loop->getLoc() : do_location(loop->getLoc()),
          std::string(keyword == "do" || !loop->testFirst() ? "do-while" : "while") +
              " loops are not allowed in WebGL 1 (GLSL ES 1.00 Appendix A §4)",
          "rewrite it as a for-loop with a constant bound, e.g. for (int i = 0; i < 16; i++) { ... if (done) break; }");
      return true;
    }
    check_for_loop(loop);
    return true;
  }

  bool visitBinary(TVisit visit, TIntermBinary* node) override {
    if (visit != glslang::EvPreVisit || !in_student(node->getLoc())) return true;
    if (node->getOp() == glslang::EOpIndexIndirect) check_index(node);
    if (is_assignment(node->getOp()) && terminals_.count(node) == 0) check_index_assignment(base_symbol(node->getLeft()), node->getLoc());
    return true;
  }

  bool visitUnary(TVisit visit, TIntermUnary* node) override {
    if (visit == glslang::EvPreVisit && is_increment(node->getOp()) && in_student(node->getLoc()) &&
        terminals_.count(node) == 0) {
      check_index_assignment(base_symbol(node->getOperand()), node->getLoc());
    }
    return true;
  }

 private:
  bool in_student(const glslang::TSourceLoc& where) const { return where.string == student_string_ && where.line > 0; }

  uint32_t student_line(const glslang::TSourceLoc& where) const {
    return static_cast<uint32_t>(where.line) + source_.first_line - 1;
  }
  uint32_t student_column(const glslang::TSourceLoc& where) const {
    uint32_t column = where.column > 0 ? static_cast<uint32_t>(where.column) : 0;
    if (where.line == 1 && column > 0) column += source_.first_column - 1;
    return column;
  }

  // The word at (or just after) a location, to tell for, while and do apart.
  std::string keyword_at(const glslang::TSourceLoc& where) const {
    const std::string line = blank_comments(student_line_text(source_, student_line(where)));
    size_t at = byte_of_column(line, student_column(where));
    if (at > 0) --at;
    while (at < line.size() && (line[at] == ' ' || line[at] == '\t')) ++at;
    size_t end = at;
    while (end < line.size() && std::isalpha(static_cast<unsigned char>(line[end]))) ++end;
    std::string word = line.substr(at, end - at);
    if (word != "for" && word != "while" && word != "do") {
      // Fall back to the first loop keyword on the line.
      for (const char* keyword : {"for", "while", "do"}) {
        size_t found = line.find(keyword);
        if (found != std::string::npos) return keyword;
      }
    }
    return word;
  }

  // glslang places a do-while at its `while`; the student's loop starts at `do`.
  glslang::TSourceLoc do_location(glslang::TSourceLoc where) const {
    for (int line = where.line; line >= 1 && line > where.line - 200; --line) {
      glslang::TSourceLoc candidate = where;
      candidate.line = line;
      const std::string text = blank_comments(student_line_text(source_, student_line(candidate)));
      for (size_t at = text.find("do"); at != std::string::npos; at = text.find("do", at + 1)) {
        const bool starts = at == 0 || !(std::isalnum(static_cast<unsigned char>(text[at - 1])) || text[at - 1] == '_');
        const bool ends = at + 2 >= text.size() || !(std::isalnum(static_cast<unsigned char>(text[at + 2])) || text[at + 2] == '_');
        if (starts && ends) {
          candidate.column = static_cast<int>(column_of_byte(text, at));
          if (line == 1) candidate.column -= static_cast<int>(source_.first_column) - 1;
          return candidate;
        }
      }
    }
    return where;
  }

  void add(const std::string& kind, const glslang::TSourceLoc& where, const std::string& message,
           const std::string& hint) {
    StaticFinding finding;
    finding.kind = kind;
    finding.severity = Diagnostic::Severity::Error;
    finding.file = source_.file;
    finding.line = student_line(where);
    finding.column = student_column(where);
    finding.stage = stage_;
    finding.message = message;
    finding.hint = hint;
    for (const StaticFinding& existing : findings) {
      if (existing.kind == kind && existing.line == finding.line) return;
    }
    findings.push_back(finding);
  }

  void check_for_loop(TIntermLoop* loop) {
    const glslang::TSourceLoc where = loop->getLoc();
    const std::string form = "a for-loop in WebGL 1 must have the form for (int i = constant; i <op> constant; i++ or "
                             "i += constant) (GLSL ES 1.00 Appendix A §4)";
    // The init must declare one int or float index from a constant expression.
    TIntermSymbol* index = nullptr;
    auto init = loop_init_.find(loop);
    TIntermNode* init_node = init == loop_init_.end() ? nullptr : init->second;
    TIntermBinary* assignment = nullptr;
    bool declared = false;
    if (init_node != nullptr) {
      if (TIntermAggregate* declaration = init_node->getAsAggregate()) {
        declared = true;
        if (declaration->getSequence().size() == 1) assignment = declaration->getSequence()[0]->getAsBinaryNode();
      } else {
        assignment = init_node->getAsBinaryNode();
      }
    }
    if (assignment != nullptr && assignment->getOp() == glslang::EOpAssign) index = assignment->getLeft()->getAsSymbolNode();
    if (index == nullptr || !declared) {
      add("webgl-loop-form", where, "the for-loop does not declare its loop index in its init; " + form,
          "declare the index in the loop: for (int i = 0; i < N; i++), with N a constant");
      return;
    }
    const glslang::TBasicType basic = index->getType().getBasicType();
    if ((basic != glslang::EbtInt && basic != glslang::EbtFloat) || index->getType().isVector()) {
      add("webgl-loop-form", where, "the loop index '" + std::string(index->getName().c_str()) +
                                        "' must be an int or a float; " + form,
          "use an int index: for (int i = 0; i < N; i++)");
      return;
    }
    if (!is_constant(assignment->getRight())) {
      add("webgl-loop-form", where, "the loop index '" + std::string(index->getName().c_str()) +
                                        "' starts from a value that is not a constant expression; " + form,
          "start from a constant and skip iterations with 'if (i < start) continue;'");
    }
    TIntermBinary* test = loop->getTest() ? loop->getTest()->getAsBinaryNode() : nullptr;
    const bool test_ok = test != nullptr && is_relational(test->getOp()) && test->getLeft()->getAsSymbolNode() &&
                         test->getLeft()->getAsSymbolNode()->getId() == index->getId() && is_constant(test->getRight());
    if (!test_ok) {
      add("webgl-loop-form", where, "the loop condition must compare the index with a constant expression; " + form,
          "loop to a constant maximum and break early: for (int i = 0; i < 64; i++) { if (i >= n) break; ... }");
    }
    TIntermTyped* terminal = loop->getTerminal();
    bool terminal_ok = false;
    if (terminal != nullptr) {
      if (TIntermUnary* unary = terminal->getAsUnaryNode()) {
        terminal_ok = is_increment(unary->getOp()) && unary->getOperand()->getAsSymbolNode() &&
                      unary->getOperand()->getAsSymbolNode()->getId() == index->getId();
      } else if (TIntermBinary* binary = terminal->getAsBinaryNode()) {
        terminal_ok = (binary->getOp() == glslang::EOpAddAssign || binary->getOp() == glslang::EOpSubAssign) &&
                      binary->getLeft()->getAsSymbolNode() &&
                      binary->getLeft()->getAsSymbolNode()->getId() == index->getId() && is_constant(binary->getRight());
      }
    }
    if (!terminal_ok) {
      add("webgl-loop-form", where, "the loop must step its index by ++, --, += constant or -= constant; " + form,
          "step the index in the loop header: i++ or i += 2");
    }
    indices_.insert(index->getId());
    index_stack_.push_back({loop, index->getId()});
    // Increments of the index in the header are allowed; the body's are not.
    if (terminal != nullptr) terminals_.insert(terminal);
  }

  void check_index_assignment(TIntermSymbol* target, const glslang::TSourceLoc& where) {
    if (target == nullptr || indices_.count(target->getId()) == 0) return;
    add("webgl-loop-form", where,
        "the loop index '" + std::string(target->getName().c_str()) +
            "' is changed inside the loop body, which WebGL 1 forbids (GLSL ES 1.00 Appendix A §4)",
        "copy it to another variable and change that, or step it only in the loop header");
  }

  void check_index(TIntermBinary* node) {
    TIntermTyped* base = node->getLeft();
    const glslang::TQualifier& qualifier = base->getQualifier();
    // Appendix A §5: a vertex shader may index uniforms with any expression.
    if (stage_ == Stage::Vertex && qualifier.storage == glslang::EvqUniform &&
        base->getType().getBasicType() != glslang::EbtSampler) {
      return;
    }
    ConstantIndexTest test(indices_);
    node->getRight()->traverse(&test);
    if (test.constant) return;
    const std::string what = base->getType().getBasicType() == glslang::EbtSampler ? "a sampler array"
                             : qualifier.storage == glslang::EvqUniform            ? "a uniform array in a fragment shader"
                             : base->getType().isArray()                            ? "an array"
                             : base->getType().isMatrix()                           ? "a matrix"
                                                                                    : "a vector";
    add("webgl-index", node->getLoc(),
        "indexing " + what + " with an expression that is not a constant-index-expression (constants and for-loop "
        "indices only) is not allowed in WebGL 1 (GLSL ES 1.00 Appendix A §5)",
        "index with a for-loop index instead: for (int i = 0; i < N; i++) { if (i == k) value = array[i]; }");
  }

  const ShaderSource& source_;
  Stage stage_;
  int student_string_;
  std::map<TIntermLoop*, TIntermNode*> loop_init_;
  std::set<long long> indices_;
  std::vector<std::pair<TIntermLoop*, long long>> index_stack_;
  std::set<const TIntermNode*> terminals_;
};

}  // namespace

std::vector<StaticFinding> check_webgl_limitations(const ShaderSource& source, Stage stage,
                                                   const MaterialOptions& options) {
  // GLSL ES 3.00 (WebGL 2) has no Appendix A limits.
  if (find_version_directive(source.text).version >= 300) return {};
  const std::shared_ptr<const ParsedStage> parsed = shared_parse(source.text, stage, options);
  if (!parsed->ok() || parsed->root() == nullptr) return {};
  const WalkPool walk_pool;
  LimitationWalk walk(source, stage, parsed->student_string());
  parsed->root()->traverse(&walk);
  return walk.findings;
}

}  // namespace glint

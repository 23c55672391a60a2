// list_functions and rename_main: a shader's user functions read from
// glslang's AST (names, types, qualifiers, calls, the globals they read),
// placed in the student's text through its code tokens, so comments and line
// breaks between the parts of a definition change nothing.
#include <algorithm>
#include <map>
#include <set>

#include <glslang/Include/intermediate.h>

#include "frontend/character_set.h"
#include "frontend/frontend.h"
#include "frontend/identifier_aliases.h"
#include "frontend/parsed_stage.h"
#include "frontend/source_tokens.h"

namespace glint {

namespace {

using glslang::TIntermAggregate;
using glslang::TIntermSymbol;
using glslang::TIntermUnary;
using glslang::TVisit;

std::string type_name(const glslang::TType& type) {
  std::string name;
  const glslang::TBasicType basic = type.getBasicType();
  if (basic == glslang::EbtStruct) {
    name = type.getTypeName().c_str();
  } else if (basic == glslang::EbtSampler) {
    name = type.getSampler().getString().c_str();
  } else if (type.isMatrix()) {
    name = type.getMatrixCols() == type.getMatrixRows()
               ? "mat" + std::to_string(type.getMatrixCols())
               : "mat" + std::to_string(type.getMatrixCols()) + "x" + std::to_string(type.getMatrixRows());
  } else if (type.isVector()) {
    const char* prefix = basic == glslang::EbtInt ? "ivec" : basic == glslang::EbtBool ? "bvec"
                         : basic == glslang::EbtUint ? "uvec" : "vec";
    name = prefix + std::to_string(type.getVectorSize());
  } else {
    name = glslang::TType::getBasicString(basic);
  }
  if (type.isArray() && type.getArraySizes() != nullptr)
    for (int dimension = 0; dimension < type.getArraySizes()->getNumDims(); ++dimension)
      name += "[" + std::to_string(type.getArraySizes()->getDimSize(dimension)) + "]";
  return name;
}

// glslang names a function by its mangled signature, "PhongReflection(vf3;vf3;".
std::string base_name(const glslang::TString& mangled) {
  const std::string name = mangled.c_str();
  return name.substr(0, name.find('('));
}

// The GLSL name of the built-in functions whose calls feedback may point at.
const char* builtin_name(glslang::TOperator op) {
  switch (op) {
    case glslang::EOpPow: return "pow";
    case glslang::EOpDot: return "dot";
    case glslang::EOpMax: return "max";
    case glslang::EOpMin: return "min";
    case glslang::EOpClamp: return "clamp";
    case glslang::EOpMix: return "mix";
    case glslang::EOpStep: return "step";
    case glslang::EOpSmoothStep: return "smoothstep";
    case glslang::EOpNormalize: return "normalize";
    case glslang::EOpReflect: return "reflect";
    case glslang::EOpLength: return "length";
    case glslang::EOpDistance: return "distance";
    case glslang::EOpCross: return "cross";
    case glslang::EOpExp: return "exp";
    case glslang::EOpLog: return "log";
    case glslang::EOpSqrt: return "sqrt";
    case glslang::EOpInverseSqrt: return "inversesqrt";
    case glslang::EOpFloor: return "floor";
    case glslang::EOpCeil: return "ceil";
    case glslang::EOpFract: return "fract";
    case glslang::EOpMod: return "mod";
    case glslang::EOpAbs: return "abs";
    case glslang::EOpSign: return "sign";
    case glslang::EOpAcos: return "acos";
    case glslang::EOpCos: return "cos";
    case glslang::EOpSin: return "sin";
    default: return nullptr;
  }
}

const char* storage_name(glslang::TStorageQualifier storage, Stage stage) {
  switch (storage) {
    case glslang::EvqUniform: return "uniform";
    case glslang::EvqVaryingIn: return stage == Stage::Vertex ? "attribute" : "varying";
    case glslang::EvqVaryingOut: return "varying";
    case glslang::EvqGlobal: return "global";
    default: return nullptr;
  }
}

std::string qualifier_name(glslang::TStorageQualifier storage) {
  switch (storage) {
    case glslang::EvqOut: return "out";
    case glslang::EvqInOut: return "inout";
    case glslang::EvqConstReadOnly: return "const in";
    default: return "in";
  }
}

// The calls and global reads of one function body.
class BodyWalk : public glslang::TIntermTraverser {
 public:
  explicit BodyWalk(Stage stage) : stage_(stage) {}

  std::vector<std::pair<std::string, glslang::TSourceLoc>> calls;  // name (mangled for user functions), where
  std::vector<GlobalRead> globals;
  std::vector<std::string> user_calls;  // mangled

  void visitSymbol(TIntermSymbol* symbol) override {
    const char* storage = storage_name(symbol->getQualifier().storage, stage_);
    if (storage == nullptr) return;
    const std::string name = symbol->getName().c_str();
    if (seen_.insert(name).second) globals.push_back({name, storage});
  }
  bool visitAggregate(TVisit visit, TIntermAggregate* node) override {
    if (visit != glslang::EvPreVisit) return true;
    if (node->getOp() == glslang::EOpFunctionCall && node->isUserDefined()) {
      calls.emplace_back(node->getName().c_str(), node->getLoc());
      user_calls.push_back(node->getName().c_str());
    } else if (const char* name = builtin_name(node->getOp())) {
      calls.emplace_back(name, node->getLoc());
    }
    return true;
  }
  bool visitUnary(TVisit visit, TIntermUnary* node) override {
    if (visit != glslang::EvPreVisit) return true;
    if (const char* name = builtin_name(node->getOp())) calls.emplace_back(name, node->getLoc());
    return true;
  }

 private:
  Stage stage_;
  std::set<std::string> seen_;
};

struct Located {
  FunctionDefinition definition;
  std::string mangled;
  std::vector<std::string> user_calls;
};

// Where a function's pieces are in the text: glslang places a definition at
// the `)` closing its parameters; from there the tokens lead back to the
// name and return type and forward to the body's closing brace.
bool place_in_text(const std::string& text, const std::vector<SourceToken>& tokens,
                   const std::vector<size_t>& line_starts, const glslang::TSourceLoc& where,
                   const std::string& name, FunctionDefinition& definition) {
  if (where.line < 1 || static_cast<size_t>(where.line) > line_starts.size()) return false;
  const size_t offset = line_starts[static_cast<size_t>(where.line) - 1] + static_cast<size_t>(std::max(where.column, 1)) - 1;
  auto spelled = [&](size_t index) { return text.substr(tokens[index].start, tokens[index].end - tokens[index].start); };
  auto found = std::lower_bound(tokens.begin(), tokens.end(), offset,
                                [](const SourceToken& token, size_t at) { return token.start < at; });
  if (found == tokens.end() || found->start != offset) return false;
  const size_t close = static_cast<size_t>(found - tokens.begin());
  if (spelled(close) != ")") return false;
  size_t open = close;
  for (int depth = 0;; --open) {
    const std::string token = spelled(open);
    if (token == ")") ++depth;
    if (token == "(" && --depth == 0) break;
    if (open == 0) return false;
  }
  if (open < 2 || spelled(open - 1) != name) return false;
  size_t first = open - 2;
  while (first > 0 && (spelled(first - 1) == "highp" || spelled(first - 1) == "mediump" || spelled(first - 1) == "lowp"))
    --first;
  size_t last = close + 1;
  if (last >= tokens.size() || spelled(last) != "{") return false;
  for (int depth = 0; last < tokens.size(); ++last) {
    const std::string token = spelled(last);
    if (token == "{") ++depth;
    if (token == "}" && --depth == 0) break;
  }
  if (last == tokens.size()) return false;
  definition.name_offset = tokens[open - 1].start;
  definition.begin = tokens[first].start;
  definition.end = tokens[last].end;
  auto line_of = [&](size_t byte) {
    return static_cast<uint32_t>(std::upper_bound(line_starts.begin(), line_starts.end(), byte) - line_starts.begin());
  };
  definition.line = line_of(definition.name_offset);
  definition.first_line = line_of(definition.begin);
  definition.last_line = line_of(definition.end - 1);
  return true;
}

}  // namespace

std::string FunctionDefinition::signature() const {
  std::string text = return_type + " " + name + "(";
  for (size_t i = 0; i < parameters.size(); ++i) {
    const FunctionParameter& parameter = parameters[i];
    text += (i ? ", " : "") + (parameter.qualifier == "in" ? "" : parameter.qualifier + " ") + parameter.type +
            (parameter.name.empty() ? "" : " " + parameter.name);
  }
  return text + ")";
}

FunctionListing list_functions(const ShaderSource& source, Stage stage, const MaterialOptions& options) {
  FunctionListing listing;
  // The same length-keeping rewrites compile_pair makes, so what compiles there parses here.
  const int version = find_version_directive(source.text).version;
  std::string text = version < 300 ? without_comment_backslashes(source.text) : source.text;
  const IdentifierAliases aliases(version < 300 ? text : std::string());
  text = aliases.apply(text);
  const std::shared_ptr<const ParsedStage> shared = shared_parse(text, stage, options);
  const ParsedStage& parsed = *shared;
  const WalkPool walk_pool;
  if (!parsed.ok()) listing.error = "the " + std::string(stage_name(stage)) + " shader does not compile";
  if (parsed.root() == nullptr) return listing;
  const std::vector<SourceToken> tokens = code_tokens(text);
  std::vector<size_t> line_starts = {0};
  for (size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_starts.push_back(i + 1);
  const uint32_t shift = source.first_line - 1;

  std::vector<Located> located;
  TIntermAggregate* root = parsed.root()->getAsAggregate();
  if (root == nullptr) return listing;
  for (TIntermNode* child : root->getSequence()) {
    TIntermAggregate* function = child->getAsAggregate();
    if (function == nullptr || function->getOp() != glslang::EOpFunction) continue;
    if (function->getLoc().string != parsed.student_string()) continue;
    Located entry;
    entry.mangled = function->getName().c_str();
    FunctionDefinition& definition = entry.definition;
    const std::string aliased_name = base_name(function->getName());
    definition.name = aliases.restore(aliased_name);
    definition.return_type = aliases.restore(type_name(function->getType()));
    const glslang::TIntermSequence& parts = function->getSequence();
    if (!parts.empty() && parts[0]->getAsAggregate() != nullptr)
      for (TIntermNode* node : parts[0]->getAsAggregate()->getSequence()) {
        TIntermSymbol* symbol = node->getAsSymbolNode();
        if (symbol == nullptr) continue;
        definition.parameters.push_back({qualifier_name(symbol->getQualifier().storage),
                                         aliases.restore(type_name(symbol->getType())),
                                         aliases.restore(symbol->getName().c_str())});
      }
    if (!place_in_text(text, tokens, line_starts, function->getLoc(), aliased_name, definition)) {
      definition.line = definition.first_line = definition.last_line =
          static_cast<uint32_t>(std::max(function->getLoc().line, 1));
      definition.begin = definition.end = definition.name_offset = std::string::npos;
    }
    definition.line += shift;
    definition.first_line += shift;
    definition.last_line += shift;
    BodyWalk walk(stage);
    for (size_t part = 1; part < parts.size(); ++part) parts[part]->traverse(&walk);
    for (const auto& [name, where] : walk.calls) {
      const uint32_t line = where.string == parsed.student_string() && where.line > 0
                                ? static_cast<uint32_t>(where.line) + shift
                                : 0;
      definition.calls.push_back({aliases.restore(base_name(glslang::TString(name.c_str()))), line});
    }
    for (GlobalRead& read : walk.globals) definition.globals.push_back({aliases.restore(read.name), read.storage});
    entry.user_calls = walk.user_calls;
    located.push_back(std::move(entry));
  }

  // A function reads the globals of the functions it calls, too (GLSL has no recursion).
  std::map<std::string, size_t> by_mangled;
  for (size_t i = 0; i < located.size(); ++i) by_mangled[located[i].mangled] = i;
  for (Located& entry : located) {
    std::vector<std::string> pending = entry.user_calls;
    std::set<std::string> visited;
    std::set<std::string> have;
    for (const GlobalRead& read : entry.definition.globals) have.insert(read.name);
    while (!pending.empty()) {
      const std::string callee = pending.back();
      pending.pop_back();
      auto found = by_mangled.find(callee);
      if (found == by_mangled.end() || !visited.insert(callee).second) continue;
      const Located& other = located[found->second];
      for (const GlobalRead& read : other.definition.globals)
        if (have.insert(read.name).second) entry.definition.globals.push_back(read);
      pending.insert(pending.end(), other.user_calls.begin(), other.user_calls.end());
    }
  }
  for (Located& entry : located) listing.functions.push_back(std::move(entry.definition));
  std::stable_sort(listing.functions.begin(), listing.functions.end(),
                   [](const FunctionDefinition& a, const FunctionDefinition& b) { return a.line < b.line; });
  return listing;
}

RenamedMain rename_main(const ShaderSource& source, Stage stage, const MaterialOptions& options,
                        const std::string& name) {
  RenamedMain renamed;
  const FunctionListing listing = list_functions(source, stage, options);
  if (!listing.error.empty()) {
    renamed.error = listing.error;
    return renamed;
  }
  for (const FunctionDefinition& function : listing.functions) {
    if (function.name != "main" || !function.parameters.empty()) continue;
    if (function.name_offset == std::string::npos) break;
    renamed.text = source.text;
    renamed.text.replace(function.name_offset, 4, name);
    return renamed;
  }
  renamed.error = "the " + std::string(stage_name(stage)) + " shader defines no main()";
  return renamed;
}

}  // namespace glint

// Shader files, HTML pages and the diagnostic display (frontend/source.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <fstream>
#include <string>

#include "frontend/diagnostics.h"
#include "frontend/frontend.h"

namespace glint {
namespace {

const std::string kPages = std::string(GLINT_SOURCE_DIR) + "/tests/data/pages/";

std::string scratch_path(const std::string& name) {
  std::filesystem::path directory = std::filesystem::path(GLINT_BINARY_DIR) / "source_test_files";
  std::filesystem::create_directories(directory);
  return (directory / name).string();
}

std::string write_scratch(const std::string& name, const std::string& bytes) {
  std::string path = scratch_path(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string read_bytes(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
}

// 1-based line of the first line of `page` (LF text) that contains `needle`.
uint32_t line_containing(const std::string& page, const std::string& needle) {
  size_t at = page.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<uint32_t>(std::count(page.begin(), page.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

std::string error_of(const std::function<void()>& load) {
  try {
    load();
  } catch (const SourceError& error) {
    return error.what();
  }
  return "(no SourceError)";
}

TEST(LoadShaderFile, MissingFileSaysWhyInOneLine) {
  std::string message = error_of([] { load_shader_file("no_such_dir/missing.vert"); });
  EXPECT_EQ(message, "cannot read 'no_such_dir/missing.vert': No such file or directory");
}

TEST(LoadShaderFile, DirectoryIsRefused) {
  std::string directory = std::filesystem::path(scratch_path("x")).parent_path().string();
  std::string message = error_of([&] { load_shader_file(directory); });
  EXPECT_NE(message.find("cannot read '" + directory + "'"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(LoadShaderFile, StripsBomAndNormalizesLineEnds) {
  std::string path = write_scratch("bom_crlf.frag", "\xEF\xBB\xBFvoid main()\r\n{\r\n  gl_FragColor = vec4(1.0);\r}\r\n");
  ShaderSource source = load_shader_file(path);
  EXPECT_EQ(source.text, "void main()\n{\n  gl_FragColor = vec4(1.0);\n}\n");
  EXPECT_EQ(source.file, path);
  EXPECT_EQ(source.first_line, 1u);
  EXPECT_EQ(source.first_column, 1u);
}

TEST(LoadShaderFile, KeepsJapaneseCommentsByteForByte) {
  std::string text = "// 頂点シェーダ\nvoid main() { /* 色 */ gl_Position = vec4(0.0); }\n";
  ShaderSource source = load_shader_file(write_scratch("japanese.vert", text));
  EXPECT_EQ(source.text, text);
}

TEST(LoadShaderFile, RejectsNulBytesNamingTheLine) {
  std::string path = write_scratch("nul.frag", std::string("void main()\n{\n}\0garbage", 24));
  std::string message = error_of([&] { load_shader_file(path); });
  EXPECT_NE(message.find("not a text file"), std::string::npos) << message;
  EXPECT_NE(message.find("line 3"), std::string::npos) << message;
}

TEST(LoadShaderFile, RejectsBinaryGarbage) {
  std::string garbage;
  for (int i = 0; i < 400; ++i) {
    garbage += static_cast<char>(1 + i % 30);
  }
  std::string message = error_of([&] { load_shader_file(write_scratch("garbage.vert", garbage)); });
  EXPECT_NE(message.find("not a text file"), std::string::npos) << message;
}

TEST(LoadShaderFile, RejectsUtf16) {
  std::string message = error_of([&] { load_shader_file(write_scratch("utf16.vert", std::string("\xFF\xFEv\0o\0", 6))); });
  EXPECT_NE(message.find("UTF-16"), std::string::npos) << message;
}

TEST(LoadShaderFile, RejectsAbsurdSizes) {
  std::string path = write_scratch("huge.vert", std::string(4u * 1024u * 1024u + 1u, ' '));
  std::string message = error_of([&] { load_shader_file(path); });
  EXPECT_NE(message.find("at most 4 MiB"), std::string::npos) << message;
  // Exactly 4 MiB is still accepted.
  std::string limit = write_scratch("limit.vert", std::string(4u * 1024u * 1024u, ' '));
  EXPECT_EQ(load_shader_file(limit).text.size(), 4u * 1024u * 1024u);
}

TEST(LoadPage, SeveralPairsWithoutIdsListsThemAll) {
  std::string page = kPages + "lecture_hint.html";
  std::string message = error_of([&] { load_page(page); });
  EXPECT_EQ(message, page + " has 2 vertex shaders (shader.vert, phong.vert) and 2 fragment shaders (shader.frag, "
                            "phong.frag): choose one pair with " + page + "#VERT_ID,FRAG_ID");
}

TEST(LoadPage, IdsPickThePairAndKeepThePageLines) {
  std::string page_path = kPages + "lecture_hint.html";
  std::string page = read_bytes(page_path);
  ShaderPair pair = load_page(page_path + "#phong.vert,phong.frag");
  EXPECT_EQ(pair.vertex.id, "phong.vert");
  EXPECT_EQ(pair.fragment.id, "phong.frag");
  EXPECT_EQ(pair.vertex.file, page_path);
  EXPECT_EQ(pair.vertex.first_line, line_containing(page, "id=\"phong.vert\">"));
  EXPECT_EQ(pair.fragment.first_line, line_containing(page, "id=\"phong.frag\">"));
  // The text starts right after '>' and keeps every line.
  std::string tag = "<script type=\"x-shader/x-fragment\" id=\"phong.frag\">";
  EXPECT_EQ(pair.fragment.first_column, 5u + tag.size());
  size_t start = page.find(tag) + tag.size();
  EXPECT_EQ(pair.fragment.text, page.substr(start, page.find("</script>", start) - start));
  // A line of the text is the page's line first_line + index.
  EXPECT_EQ(student_line_text(pair.fragment, line_containing(page, "dot( R, V )")),
            "         float ds = pow( max( dot( R, V ), 0.0 ), n );");
}

TEST(LoadPage, SwappedIdsAreAcceptedByType) {
  std::string page = kPages + "lecture_hint.html";
  ShaderPair pair = load_page(page + "#shader.frag,shader.vert");
  EXPECT_EQ(pair.vertex.id, "shader.vert");
  EXPECT_EQ(pair.fragment.id, "shader.frag");
  EXPECT_NE(pair.fragment.text.find("void main(\n"), std::string::npos);
}

TEST(LoadPage, UnknownIdListsTheIds) {
  std::string page = kPages + "lecture_hint.html";
  std::string message = error_of([&] { load_page(page + "#phong.vert,phong.fragment"); });
  EXPECT_NE(message.find("no script with id 'phong.fragment'"), std::string::npos) << message;
  EXPECT_NE(message.find("(shader.frag, phong.frag)"), std::string::npos) << message;
}

TEST(LoadPage, TwoVertexIdsAreRefused) {
  std::string page = kPages + "several_pairs.html";
  std::string message = error_of([&] { load_page(page + "#gouraud.vert,phong.vert"); });
  EXPECT_NE(message.find("are both vertex shaders"), std::string::npos) << message;
}

TEST(LoadPage, OneIdIsNotEnough) {
  std::string page = kPages + "several_pairs.html";
  std::string message = error_of([&] { load_page(page + "#phong.vert"); });
  EXPECT_NE(message.find("#VERT_ID,FRAG_ID"), std::string::npos) << message;
}

TEST(LoadPage, JavaScriptBlocksAreNotShaders) {
  std::string page_path = kPages + "several_pairs.html";
  ShaderPair pair = load_page(page_path + "#gouraud.vert , gouraud.frag");
  EXPECT_EQ(pair.fragment.text, "\nvarying vec3 point_color;\nvoid main() { gl_FragColor = vec4( point_color, 1.0 ); }\n");
  EXPECT_EQ(pair.fragment.first_line, line_containing(read_bytes(page_path), "id=\"gouraud.frag\""));
}

TEST(LoadPage, OnePairNeedsNoIdsAndBomCrlfChangeNothing) {
  ShaderPair lf = load_page(kPages + "one_pair_lf.html");
  ShaderPair crlf = load_page(kPages + "one_pair_bom_crlf.html");
  EXPECT_EQ(lf.vertex.id, "gouraud.vert");
  EXPECT_EQ(lf.fragment.id, "gouraud.frag");
  EXPECT_EQ(crlf.vertex.text, lf.vertex.text);
  EXPECT_EQ(crlf.fragment.text, lf.fragment.text);
  EXPECT_EQ(crlf.vertex.first_line, lf.vertex.first_line);
  EXPECT_EQ(crlf.fragment.first_line, lf.fragment.first_line);
  EXPECT_EQ(crlf.fragment.first_column, lf.fragment.first_column);
  EXPECT_EQ(crlf.vertex.text.find('\r'), std::string::npos);
}

TEST(LoadPage, AttributesInAnyOrderAndQuoting) {
  std::string page = read_bytes(kPages + "one_pair_lf.html");
  ShaderPair pair = load_page(kPages + "one_pair_lf.html");
  // id='…' before type='X-Shader/X-Vertex'; type=… id=… unquoted; </SCRIPT>.
  EXPECT_EQ(pair.vertex.first_line, line_containing(page, "<script id='gouraud.vert'"));
  EXPECT_EQ(pair.fragment.first_line, line_containing(page, "<script type=x-shader/x-fragment"));
  std::string tag = "<script type=x-shader/x-fragment id=gouraud.frag>";
  EXPECT_EQ(pair.fragment.first_column, 1u + tag.size());
  // Whitespace before the code stays, so columns are the page's.
  EXPECT_EQ(pair.fragment.text.rfind("   varying vec3 point_color;", 0), 0u);
  EXPECT_EQ(pair.fragment.text.find("</"), std::string::npos);
}

TEST(LoadPage, JapaneseCommentsPassThroughUntouched) {
  ShaderPair pair = load_page(kPages + "one_pair_bom_crlf.html");
  EXPECT_NE(pair.vertex.text.find("// 頂点シェーダ（グーロー）\n"), std::string::npos);
  EXPECT_NE(pair.vertex.text.find("/* ランバート反射\n   ka: 環境光, kd: 拡散反射 */"), std::string::npos);
  EXPECT_NE(pair.fragment.text.find("// 補間された色"), std::string::npos);
}

TEST(LoadPage, CommentedOutBlocksAreIgnored) {
  // The page's <!-- … --> holds an "old.vert" block: with it, the page would have two vertex shaders.
  ShaderPair pair = load_page(kPages + "one_pair_lf.html");
  EXPECT_EQ(pair.vertex.id, "gouraud.vert");
  std::string message = error_of([&] { load_page(kPages + "one_pair_lf.html#old.vert,gouraud.frag"); });
  EXPECT_NE(message.find("no script with id 'old.vert'"), std::string::npos) << message;
}

TEST(LoadPage, MissingFragmentShader) {
  std::string page = kPages + "only_vertex.html";
  std::string message = error_of([&] { load_page(page); });
  EXPECT_EQ(message, page + " has 1 vertex shader (only.vert) and no fragment shader: a page needs one vertex and one "
                            "fragment shader");
}

TEST(LoadPage, PageWithoutShaders) {
  std::string page = write_scratch("plain.html", "<html><script>var a = 1;</script></html>\n");
  std::string message = error_of([&] { load_page(page); });
  EXPECT_NE(message.find("has no <script type=\"x-shader/x-vertex\">"), std::string::npos) << message;
}

TEST(LoadPage, MissingPage) {
  std::string message = error_of([] { load_page("nowhere/page.html#a.vert,a.frag"); });
  EXPECT_EQ(message, "cannot read 'nowhere/page.html': No such file or directory");
}

TEST(LoadPage, UnterminatedScriptRunsToTheEnd) {
  std::string page = write_scratch("unterminated.html",
                                   "<script type=\"x-shader/x-vertex\" id=\"v\">void main() {}</script>\n"
                                   "<script type=\"x-shader/x-fragment\" id=\"f\">\nvoid main() {}\n");
  ShaderPair pair = load_page(page);
  EXPECT_EQ(pair.vertex.text, "void main() {}");
  EXPECT_EQ(pair.fragment.text, "\nvoid main() {}\n");
  EXPECT_EQ(pair.fragment.first_line, 2u);
}

TEST(TextHelpers, StudentLinesAndColumns) {
  ShaderSource source;
  source.text = "  void main()\n{\n\tx = 1;\n}\n";
  source.first_line = 10;
  source.first_column = 5;
  EXPECT_EQ(student_line_text(source, 10), "      void main()");  // padded to the page's columns
  EXPECT_EQ(student_line_text(source, 12), "\tx = 1;");
  EXPECT_EQ(student_line_text(source, 9), "");
  EXPECT_EQ(student_line_text(source, 14), "");
  EXPECT_EQ(last_student_line(source), 13u);
  EXPECT_EQ(column_of_byte("日本 x", 7), 4u);  // two 3-byte characters and a space
  EXPECT_EQ(byte_of_column("日本 x", 4), 7u);
  EXPECT_EQ(blank_comments("a // 色\nb /* c\nd */ e"),
            "a" + std::string(7, ' ') + "\nb" + std::string(5, ' ') + "\n" + std::string(5, ' ') + "e");
}

Diagnostic sample(Diagnostic::Severity severity) {
  Diagnostic diagnostic;
  diagnostic.severity = severity;
  diagnostic.file = "phong.html";
  diagnostic.line = 52;
  diagnostic.column = 39;
  diagnostic.message = "'V': undeclared identifier";
  diagnostic.source_line = "         float ds = pow( max( dot( R, V ), 0.0 ), n );";
  return diagnostic;
}

TEST(FormatDiagnostic, ErrorWithCaretAndHint) {
  Diagnostic diagnostic = sample(Diagnostic::Severity::Error);
  diagnostic.hint = "declare it";
  EXPECT_EQ(format_diagnostic(diagnostic),
            "phong.html:52:39: error: 'V': undeclared identifier\n"
            "         float ds = pow( max( dot( R, V ), 0.0 ), n );\n"
            "                                      ^\n"
            "  hint: declare it\n");
}

TEST(FormatDiagnostic, WarningAndNoteWithoutHint) {
  EXPECT_EQ(format_diagnostic(sample(Diagnostic::Severity::Warning)).substr(0, 29), "phong.html:52:39: warning: 'V");
  std::string note = format_diagnostic(sample(Diagnostic::Severity::Note));
  EXPECT_EQ(note.substr(0, 26), "phong.html:52:39: note: 'V");
  EXPECT_EQ(note.find("hint"), std::string::npos);
}

TEST(FormatDiagnostic, TabsExpandInBothLines) {
  Diagnostic diagnostic = sample(Diagnostic::Severity::Error);
  diagnostic.source_line = "\tx = V;";
  diagnostic.column = 6;  // 'V' is the sixth character
  EXPECT_EQ(format_diagnostic(diagnostic), "phong.html:52:6: error: 'V': undeclared identifier\n"
                                           "        x = V;\n"
                                           "            ^\n");
}

TEST(FormatDiagnostic, WideCharactersTakeTwoColumns) {
  Diagnostic diagnostic = sample(Diagnostic::Severity::Error);
  diagnostic.source_line = "/*色*/ V;";
  diagnostic.column = 7;
  std::string text = format_diagnostic(diagnostic);
  EXPECT_NE(text.find("\n/*色*/ V;\n       ^\n"), std::string::npos) << text;
}

TEST(FormatDiagnostic, CaretPastTheEndAndNoColumnOrLine) {
  Diagnostic diagnostic = sample(Diagnostic::Severity::Error);
  diagnostic.source_line = "x = 1";
  diagnostic.column = 6;  // where a missing ';' goes
  EXPECT_NE(format_diagnostic(diagnostic).find("\nx = 1\n     ^\n"), std::string::npos);
  diagnostic.column = 0;
  EXPECT_EQ(format_diagnostic(diagnostic), "phong.html:52: error: 'V': undeclared identifier\nx = 1\n");
  diagnostic.line = 0;
  EXPECT_EQ(format_diagnostic(diagnostic), "phong.html: error: 'V': undeclared identifier\n");
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// Bad pages never crash: fragments of tags, quotes and comments in any order.
TEST(Robustness, GarbagePagesNeverCrash) {
  const std::string pieces[] = {"<script", " type=", "\"x-shader/x-vertex\"", "'x-shader/x-fragment'", " id=", "a",
                                "\"b\"", ">", "</script>", "</scr", "<!--", "-->", "\n", "\r", "void main() {}", "'",
                                "\"", "<", "/", "#", "日本", "\xEF\xBB\xBF"};
  uint32_t state = 777;
  auto next = [&state]() {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  for (int round = 0; round < 500; ++round) {
    std::string page;
    int count = 1 + static_cast<int>(next() % 30);
    for (int k = 0; k < count; ++k) {
      page += pieces[next() % std::size(pieces)];
    }
    std::string path = write_scratch("garbage.html", page);
    for (const std::string& ids : {std::string(), std::string("#a,b"), std::string("#b,a"), std::string("#,")}) {
      try {
        ShaderPair pair = load_page(path + ids);
        EXPECT_GE(pair.vertex.first_line, 1u);
        EXPECT_EQ(pair.vertex.text.find('\r'), std::string::npos);
      } catch (const SourceError& error) {
        EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos);
      }
    }
  }
}

}  // namespace
}  // namespace glint

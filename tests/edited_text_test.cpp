// frontend/edited_text.h: positions in an edited shader text read back in
// the student's text, across insertions, a replacement and a new line.
#include "frontend/edited_text.h"

#include <gtest/gtest.h>

namespace {

using glint::EditedText;

std::pair<uint32_t, uint32_t> original(const EditedText& text, uint32_t line, uint32_t column) {
  text.original_position(line, column);
  return {line, column};
}

TEST(EditedText, PositionsAfterAnInsertionOnTheLineShiftBack) {
  EditedText text("void main() { x = 1.0; }\nfloat y;\n");
  text.insert(0, "float probe; ");  // 13 characters before everything on line 1
  EXPECT_EQ(text.text().substr(0, 18), "float probe; void ");
  EXPECT_EQ(original(text, 1, 14), std::make_pair(1u, 1u)) << "'void' was at column 1";
  EXPECT_EQ(original(text, 1, 3), std::make_pair(1u, 1u)) << "inside the insertion: where it was made";
  EXPECT_EQ(original(text, 2, 7), std::make_pair(2u, 7u)) << "other lines keep their columns";
}

TEST(EditedText, AReplacementOfAnotherLengthAndLaterEditsCompose) {
  EditedText text("void main() { x = 1.0; }\n");
  text.replace(5, 4, "student_main");  // main -> student_main, 8 characters longer
  text.insert(text.text().size(), "\nvoid main() { student_main(); }\n");
  text.insert(0, "int n; ");
  // 'x' was at column 15; now it is 7 + 8 characters further on.
  EXPECT_EQ(text.text().find('x') + 1, 30u);
  EXPECT_EQ(original(text, 1, 30), std::make_pair(1u, 15u));
  // The new main, on lines the student never wrote, maps to the end of the text.
  const auto [line, column] = original(text, 3, 5);
  EXPECT_EQ(line, 2u);
  EXPECT_EQ(column, 1u);
  EXPECT_EQ(original(text, 1, 0), std::make_pair(1u, 0u)) << "an unknown column stays unknown";
}

TEST(EditedText, AnUneditedTextMapsToItself) {
  const EditedText text("a\nbc\n");
  EXPECT_EQ(original(text, 2, 2), std::make_pair(2u, 2u));
}

}  // namespace

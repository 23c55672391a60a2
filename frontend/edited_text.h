// A shader text with the edits made to it recorded, so that a position in
// the edited text (where glslang and the executor report an error) can be
// read back as the position in the student's text. The probe rewrite
// renames main and inserts code on the student's lines; without the map, a
// column on such a line would point past what the student wrote.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace glint {

class EditedText {
 public:
  explicit EditedText(std::string original) : text_(std::move(original)) {}

  const std::string& text() const { return text_; }
  // Replaces `erased` characters at `offset` of the current text by `inserted`.
  void replace(size_t offset, size_t erased, const std::string& inserted);
  void insert(size_t offset, const std::string& inserted) { replace(offset, 0, inserted); }

  // Where 1-based (line, column) of the current text was in the original;
  // a position inside inserted text is where the insertion was made.
  // Column 0 (unknown) stays 0.
  void original_position(uint32_t& line, uint32_t& column) const;

 private:
  struct Edit {
    size_t offset, erased, inserted;
  };
  std::string text_;
  std::string original_;  // kept from the first edit on, to count its lines
  std::vector<Edit> edits_;  // in the order they were made
};

}  // namespace glint

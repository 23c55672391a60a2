#include "frontend/edited_text.h"

#include <algorithm>

namespace glint {

namespace {

size_t offset_at(const std::string& text, uint32_t line, uint32_t column) {
  size_t offset = 0;
  for (uint32_t current = 1; current < line; ++current) {
    const size_t newline = text.find('\n', offset);
    if (newline == std::string::npos) return text.size();
    offset = newline + 1;
  }
  return std::min(offset + (column > 0 ? column - 1 : 0), text.size());
}

}  // namespace

void EditedText::replace(size_t offset, size_t erased, const std::string& inserted) {
  if (edits_.empty()) original_ = text_;
  offset = std::min(offset, text_.size());
  erased = std::min(erased, text_.size() - offset);
  text_.replace(offset, erased, inserted);
  edits_.push_back(Edit{offset, erased, inserted.size()});
}

void EditedText::original_position(uint32_t& line, uint32_t& column) const {
  if (edits_.empty() || line == 0) return;
  size_t offset = offset_at(text_, line, column == 0 ? 1 : column);
  // Undo the edits, the last first: each was made on the text before it.
  for (auto edit = edits_.rbegin(); edit != edits_.rend(); ++edit) {
    if (offset < edit->offset) continue;
    offset = offset < edit->offset + edit->inserted ? edit->offset : offset - edit->inserted + edit->erased;
  }
  offset = std::min(offset, original_.size());
  const size_t line_start = offset == 0 ? 0 : original_.rfind('\n', offset - 1);
  line = static_cast<uint32_t>(std::count(original_.begin(), original_.begin() + static_cast<std::ptrdiff_t>(offset), '\n') + 1);
  if (column != 0)
    column = static_cast<uint32_t>(line_start == std::string::npos || offset == 0 ? offset + 1 : offset - line_start);
}

}  // namespace glint

#include "tools/debug/expression_text.h"

#include <cctype>

namespace glint {

namespace {

bool identifier_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool identifier_part(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// One identifier of an expression: the bytes [begin, end), and whether a '.' precedes it.
struct Word {
  size_t begin = 0, end = 0;
  bool after_dot = false;
};

// Identifiers outside numbers (1.5e3 holds an 'e'), in order.
std::vector<Word> words(const std::string& text) {
  std::vector<Word> found;
  char previous = 0;  // the last character that is not a blank
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && i + 1 < text.size() &&
                                                        std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
      // A number, exponent and suffix included.
      while (i < text.size() && (identifier_part(text[i]) || text[i] == '.' ||
                                 ((text[i] == '+' || text[i] == '-') && (text[i - 1] == 'e' || text[i - 1] == 'E')))) {
        ++i;
      }
      previous = '0';
      continue;
    }
    if (identifier_start(c)) {
      Word word;
      word.begin = i;
      while (i < text.size() && identifier_part(text[i])) ++i;
      word.end = i;
      word.after_dot = previous == '.';
      found.push_back(word);
      previous = 'a';
      continue;
    }
    if (c != ' ' && c != '\t') previous = c;
    ++i;
  }
  return found;
}

}  // namespace

std::vector<std::string> expression_names(const std::string& expression) {
  std::vector<std::string> names;
  for (const Word& word : words(expression)) {
    if (!word.after_dot) names.push_back(expression.substr(word.begin, word.end - word.begin));
  }
  return names;
}

}  // namespace glint

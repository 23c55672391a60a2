// How the tools speak on a terminal: errors and warnings in colour, as
// compilers print them, but only on a terminal (never when piped or
// redirected) and never when NO_COLOR is set (https://no-color.org).
#pragma once

#include <string>
#include <vector>

namespace glint {

enum class Stream { Output, Errors };

// Whether text written to `stream` may carry colour: it is a terminal and
// NO_COLOR is unset or empty.
bool colour_enabled(Stream stream);

// Text in a diagnostic's colours: the severity labels ("error:",
// "warning:", "note:") of each message's first line and the caret lines
// under source lines. Returns `text` itself when `colour` is false.
std::string painted(const std::string& text, bool colour);

// "warning: TEXT" (one or more lines) on standard error, coloured there
// when colour_enabled(Stream::Errors).
void print_warning(const std::string& text);

// "PREFIX: TEXT" on standard error with PREFIX painted as an error, for the
// one-line messages a command ends with ("glint render: cannot write …").
void print_error(const std::string& prefix, const std::string& text);

// The candidate `typed` most likely misspells (at most two edits away, or
// one it begins), for "did you mean"; "" when none is close.
std::string closest_spelling(const std::string& typed, const std::vector<std::string>& candidates);

}  // namespace glint

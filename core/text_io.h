/// Small text-file helpers shared by every writer and reader: shortest round-trip number
/// formatting (std::to_chars, so output is exact and byte-identical run to run), atomic writes,
/// and numeric field parsing that names file:line on error.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace viomc::core {

/// Appends the shortest decimal text that reads back to exactly `value`.
void AppendNumber(std::string* out, double value);
/// Appends an integer.
void AppendNumber(std::string* out, long long value);
/// Appends a result: `value` as AppendNumber writes it when finite, nothing otherwise, so an
/// undefined result is an empty CSV field and never "nan" or "inf" (docs/design.md section 2.7).
void AppendResult(std::string* out, double value);

/// Writes `content` to `path` atomically: a temporary file beside it, then rename. Throws
/// IoError naming the path on failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Reads a whole file; throws InvalidInput("PATH: cannot read") when it cannot be opened.
std::string ReadFile(const std::string& path);

/// Calls visit(line, line_number) for every line of text after a leading UTF-8 BOM, the line
/// without its '\n' and a trailing '\r', numbered from 1; stops when visit returns false.
template <class Visit>
void ForEachLine(std::string_view text, Visit visit) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  size_t start = 0;
  int line_number = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    start = end + 1;
    if (!visit(line, ++line_number)) return;
  }
}

/// Splits a line at `separator` (',' for CSV) or, when separator is 0, at runs of white space.
std::vector<std::string_view> SplitFields(std::string_view line, char separator);

/// Parses a finite double; throws InvalidInput("WHERE: WHAT 'text' is not a finite number").
double ParseFinite(std::string_view text, const std::string& where, const char* what);

/// Parses a signed 64-bit integer; throws InvalidInput("WHERE: WHAT 'text' is not an integer").
long long ParseInteger(std::string_view text, const std::string& where, const char* what);

/// `text` as a message may quote it: at most `max_chars` characters (then "... (N characters)"),
/// line breaks and other control characters shown as '?', so a message stays one short line.
std::string Excerpt(std::string_view text, size_t max_chars = 60);

/// True when `name` may become part of a file name or a CSV field: 1 to 64 characters of
/// letters, digits, '.', '_' and '-', starting with a letter or a digit (so never "..", "/", ",").
bool IsSafeName(std::string_view name);

/// Throws InvalidInput("WHERE: WHAT 'name' is not a valid name (...)") unless IsSafeName(name).
void CheckSafeName(std::string_view name, const std::string& where, const char* what);

}  // namespace viomc::core

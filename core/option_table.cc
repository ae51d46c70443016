#include "core/option_table.h"

#include "core/validation.h"

namespace viomc::core {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
    text += names[i];
  }
  return text;
}

int FindName(const std::vector<std::string>& names, std::string_view name) {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::string NotANameMessage(const std::string& option, const std::vector<std::string>& names,
                            const std::string& text) {
  return option + " must be " + JoinNames(names) + " (got '" + text + "')";
}

bool CheckOptionRange(const char* name, double value, const OptionRange& range, std::string* why) {
  switch (range.kind) {
    case OptionRange::kClosed:
      return CheckRange(name, value, range.lo, range.hi, why);
    case OptionRange::kPositive:
      return CheckPositive(name, value, why);
    case OptionRange::kNonNegative:
      return CheckNonNegative(name, value, why);
    case OptionRange::kPositiveAtMost:
      if (value > 0.0 && value <= range.hi) return true;
      if (why) {
        *why = std::string(name) + " must be in (0, " + FormatNumber(range.hi) + "] (got " +
               FormatNumber(value) + ")";
      }
      return false;
    case OptionRange::kZeroOrClosed:
      if (value == 0.0 || (value >= range.lo && value <= range.hi)) return true;
      if (why) {
        *why = std::string(name) + " must be 0 or in [" + FormatNumber(range.lo) + ", " +
               FormatNumber(range.hi) + "] (got " + FormatNumber(value) + ")";
      }
      return false;
    case OptionRange::kUnchecked:
      break;
  }
  return true;
}

}  // namespace viomc::core

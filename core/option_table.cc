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
    case OptionRange::kUnchecked:
      break;
  }
  return true;
}

}  // namespace viomc::core

/// Options declared once: an options struct T lists its command-line options (name, field, range,
/// help) in `static const OptionTable<T>& Table()`, next to its IsValid. Its range checks, the
/// command line and INI section (experiments/cli/command_line.h) and the manifest's configuration
/// are all read from that table. No command-line library here.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "core/errors.h"
#include "core/text_io.h"

namespace viomc::core {

/// The values an option accepts; the messages are those of core/validation.h.
struct OptionRange {
  enum Kind { kUnchecked, kClosed, kPositive, kNonNegative, kPositiveAtMost, kZeroOrClosed };
  Kind kind = kUnchecked;
  double lo = 0.0, hi = 0.0;  ///< kClosed, kZeroOrClosed: lo <= value <= hi; kPositiveAtMost: hi
};

/// lo <= value <= hi: "NAME must be in [lo, hi] (got v)".
inline OptionRange InRange(double lo, double hi) { return {OptionRange::kClosed, lo, hi}; }
/// value > 0.
inline OptionRange Positive() { return {OptionRange::kPositive}; }
/// value >= 0.
inline OptionRange NonNegative() { return {OptionRange::kNonNegative}; }
/// 0 < value <= hi: "NAME must be in (0, hi] (got v)".
inline OptionRange PositiveAtMost(double hi) { return {OptionRange::kPositiveAtMost, 0.0, hi}; }
/// value == 0 (a default chosen elsewhere) or lo <= value <= hi.
inline OptionRange ZeroOrInRange(double lo, double hi) {
  return {OptionRange::kZeroOrClosed, lo, hi};
}
/// Not checked by the table: the struct's IsValid checks it against another field.
inline OptionRange CheckedAgainstAnotherField() { return {}; }

/// An enum option: its field read and written as the enumerator's value 0, 1, ..., and the
/// names of those enumerators on the command line.
template <class T>
struct EnumField {
  std::function<int(const T&)> get;
  std::function<void(T*, int)> set;
  std::vector<std::string> names;
};

/// The enum field `field` of T, its enumerators 0, 1, ... called `names`.
template <class T, class E>
EnumField<T> Enum(E T::*field, std::vector<std::string> names) {
  static_assert(std::is_enum_v<E>, "Enum() takes an enum field");
  return {[field](const T& object) { return static_cast<int>(object.*field); },
          [field](T* object, int value) { object->*field = static_cast<E>(value); },
          std::move(names)};
}

/// One command-line option of the options struct T.
template <class T>
struct Option {
  const char* name;  ///< command-line name, e.g. "max-features" (--ekf.max-features)
  std::variant<int T::*, double T::*, bool T::*, EnumField<T>> field;
  OptionRange range;  ///< of int and double fields
  const char* help;   ///< an enum option's names are appended ("huber, cauchy or none")
};

/// Every command-line option of T, in the order --help lists them.
template <class T>
using OptionTable = std::vector<Option<T>>;

/// "a", "a or b", "a, b or c".
std::string JoinNames(const std::vector<std::string>& names);

/// The position of `name` in `names`, or -1.
int FindName(const std::vector<std::string>& names, std::string_view name);

/// "OPTION must be a, b or c (got 'TEXT')".
std::string NotANameMessage(const std::string& option, const std::vector<std::string>& names,
                            const std::string& text);

/// True when `value` is in `range`; otherwise sets *why (core/validation.h's messages).
bool CheckOptionRange(const char* name, double value, const OptionRange& range, std::string* why);

/// The option of `table` called `name`, or nullptr.
template <class T>
const Option<T>* FindOption(const OptionTable<T>& table, std::string_view name) {
  for (const Option<T>& option : table) {
    if (name == option.name) return &option;
  }
  return nullptr;
}

/// True when every option of `table` is in its range (and every enum a named enumerator);
/// otherwise says why, starting with the option's name.
template <class T>
bool CheckOptions(const OptionTable<T>& table, const T& object, std::string* why) {
  for (const Option<T>& option : table) {
    const bool ok = std::visit(
        [&](const auto& field) {
          using F = std::decay_t<decltype(field)>;
          if constexpr (std::is_same_v<F, EnumField<T>>) {
            const int value = field.get(object);
            if (value >= 0 && value < static_cast<int>(field.names.size())) return true;
            if (why) *why = NotANameMessage(option.name, field.names, std::to_string(value));
            return false;
          } else if constexpr (std::is_same_v<F, bool T::*>) {
            return true;
          } else {
            return CheckOptionRange(option.name, object.*field, option.range, why);
          }
        },
        option.field);
    if (!ok) return false;
  }
  return true;
}

/// The canonical text of an option's value: the shortest decimal that reads back as the same
/// number ("0.1", "1e-05"), "true" or "false", an enumerator's name.
template <class T>
std::string OptionText(const Option<T>& option, const T& object) {
  std::string text;
  std::visit(
      [&](const auto& field) {
        using F = std::decay_t<decltype(field)>;
        if constexpr (std::is_same_v<F, EnumField<T>>) {
          const int value = field.get(object);
          text = value >= 0 && value < static_cast<int>(field.names.size()) ? field.names[value]
                                                                            : std::to_string(value);
        } else if constexpr (std::is_same_v<F, bool T::*>) {
          text = object.*field ? "true" : "false";
        } else if constexpr (std::is_same_v<F, int T::*>) {
          AppendNumber(&text, static_cast<long long>(object.*field));
        } else {
          AppendNumber(&text, object.*field);
        }
      },
      option.field);
  return text;
}

/// Sets the option's field of *object from `text` as the command line writes it: a number, true
/// or false, an enumerator's name. Throws InvalidInput("WHERE: ...") for text that is none of
/// these; the range is left to CheckOptions.
template <class T>
void SetOptionFromText(const Option<T>& option, std::string_view text, const std::string& where,
                       T* object) {
  std::visit(
      [&](const auto& field) {
        using F = std::decay_t<decltype(field)>;
        if constexpr (std::is_same_v<F, EnumField<T>>) {
          const int value = FindName(field.names, text);
          if (value < 0) {
            throw InvalidInput(where + ": " +
                               NotANameMessage(option.name, field.names, std::string(text)));
          }
          field.set(object, value);
        } else if constexpr (std::is_same_v<F, bool T::*>) {
          if (text != "true" && text != "false") {
            throw InvalidInput(where + ": " + option.name + " must be true or false (got '" +
                               std::string(text) + "')");
          }
          object->*field = text == "true";
        } else if constexpr (std::is_same_v<F, int T::*>) {
          const long long value = ParseInteger(text, where, option.name);
          if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
            throw InvalidInput(where + ": " + option.name + " '" + std::string(text) +
                               "' is out of an int's range");
          }
          object->*field = static_cast<int>(value);
        } else {
          object->*field = ParseFinite(text, where, option.name);
        }
      },
      option.field);
}

/// Adds PREFIX + name -> OptionText for every option of T::Table() to *texts.
template <class T>
void AppendOptionTexts(const T& object, const std::string& prefix,
                       std::map<std::string, std::string>* texts) {
  for (const Option<T>& option : T::Table()) {
    (*texts)[prefix + option.name] = OptionText(option, object);
  }
}

}  // namespace viomc::core

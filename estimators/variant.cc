#include "estimators/variant.h"

#include <algorithm>
#include <tuple>

#include "core/errors.h"
#include "core/option_table.h"
#include "core/text_io.h"
#include "estimators/estimator.h"

namespace viomc::estimators {
namespace {

bool IsBackEnd(std::string_view name) {
  const std::vector<std::string> names = EstimatorNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool IsVariantName(std::string_view name) {
  if (name.empty() || name.size() > 64 || name[0] < 'a' || name[0] > 'z') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
  });
}

}  // namespace

EstimatorOptions Variant::Resolve(const EstimatorOptions& options) const {
  const std::string where = "--variant " + name;
  EstimatorOptions resolved = options;
  bool found = false;
  EstimatorOptions::ForEach(resolved, [&](const std::string& backend, const char*, auto& member) {
    if (backend != base) return;
    found = true;
    using Member = std::decay_t<decltype(member)>;
    for (const auto& [key, value] : overrides) {
      const std::string prefix = backend + ".";
      const auto* option = key.rfind(prefix, 0) == 0
                               ? core::FindOption(Member::Table(), key.substr(prefix.size()))
                               : nullptr;
      if (option == nullptr) {
        throw core::InvalidInput(where + ": " + key + " is not an option of " + backend +
                                 " (see viomc sweep --help: --" + backend + ".NAME)");
      }
      core::SetOptionFromText(*option, value, where, &member);
    }
    std::string why;
    if (!member.IsValid(&why)) throw core::InvalidInput(where + ": " + backend + "." + why);
  });
  if (!found) {
    throw core::InvalidInput(where + ": unknown back-end '" + base +
                             "' (valid: " + core::JoinNames(EstimatorNames()) + ")");
  }
  return resolved;
}

std::string Variant::Definition() const {
  std::string text = name + "=" + base;
  for (size_t i = 0; i < overrides.size(); ++i) {
    text += (i == 0 ? ":" : ",") + overrides[i].first + "=" + overrides[i].second;
  }
  return text;
}

Variant ParseVariant(std::string_view text) {
  const std::string where = "--variant '" + std::string(text) + "'";
  auto fail = [&](const std::string& why) { throw core::InvalidInput(where + ": " + why); };
  const size_t equals = text.find('=');
  if (equals == std::string_view::npos) fail("expected NAME=BASE[:OPTION=VALUE,...]");
  Variant variant;
  variant.name = std::string(text.substr(0, equals));
  std::string_view rest = text.substr(equals + 1);
  const size_t colon = rest.find(':');
  variant.base = std::string(rest.substr(0, colon));
  if (!IsVariantName(variant.name)) {
    fail("the name '" + variant.name +
         "' is not lower-case letters, digits, '-' and '_' starting with a letter");
  }
  if (IsBackEnd(variant.name)) fail("'" + variant.name + "' is a back-end's own name");
  if (!IsBackEnd(variant.base)) {
    fail("unknown back-end '" + variant.base + "' (valid: " + core::JoinNames(EstimatorNames()) +
         ")");
  }
  if (colon != std::string_view::npos) {
    for (std::string_view item : core::SplitFields(rest.substr(colon + 1), ',')) {
      const size_t eq = item.find('=');
      if (eq == std::string_view::npos || eq == 0 || eq + 1 == item.size()) {
        fail("expected OPTION=VALUE, got '" + std::string(item) + "'");
      }
      std::string key(item.substr(0, eq));
      for (const auto& [other, value] : variant.overrides) {
        if (other == key) fail(key + " is given twice");
      }
      variant.overrides.emplace_back(std::move(key), std::string(item.substr(eq + 1)));
    }
  }
  variant.Resolve(EstimatorOptions{});  // an unknown option or ill-formed value fails here
  return variant;
}

Variant FindVariant(const std::string& name, const std::vector<Variant>& definitions,
                    const char* option) {
  if (IsBackEnd(name)) return {name, name, {}};
  for (const Variant& v : definitions) {
    if (v.name == name) return v;
  }
  std::string valid;
  for (const std::string& b : EstimatorNames()) valid += (valid.empty() ? "" : ", ") + b;
  for (const Variant& v : definitions) valid += ", " + v.name;
  throw core::InvalidInput("--" + std::string(option) + ": unknown estimator '" + name +
                           "' (valid: " + valid +
                           "); define others with --variant NAME=BASE:OPTION=VALUE,...");
}

std::vector<Variant> SelectVariants(const std::vector<std::string>& names,
                                    const std::vector<Variant>& definitions) {
  for (size_t i = 0; i < definitions.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (definitions[i].name == definitions[j].name) {
        throw core::InvalidInput("--variant: '" + definitions[i].name + "' is defined twice");
      }
    }
  }
  std::vector<Variant> selected;
  auto select = [&](const Variant& v) {
    for (const Variant& s : selected) {
      if (s.name == v.name) return;
    }
    selected.push_back(v);
  };
  if (names.empty()) {
    for (const std::string& b : DefaultEstimatorNames()) select({b, b, {}});
    for (const Variant& d : definitions) select(d);
  }
  for (const std::string& name : names) select(FindVariant(name, definitions, "estimators"));
  // Canonical order: back-ends as EstimatorNames() lists them, each followed by its variants.
  const std::vector<std::string> backends = EstimatorNames();
  auto rank = [&](const Variant& v) {
    const auto b = std::find(backends.begin(), backends.end(), v.base) - backends.begin();
    return std::make_tuple(b, v.name != v.base, v.name);
  };
  std::sort(selected.begin(), selected.end(),
            [&](const Variant& a, const Variant& b) { return rank(a) < rank(b); });
  return selected;
}

void AppendVariantTexts(const Variant& variant, const EstimatorOptions& resolved,
                        std::map<std::string, std::string>* texts) {
  EstimatorOptions::ForEach(resolved,
                            [&](const std::string& backend, const char*, const auto& member) {
                              if (backend == variant.base)
                                core::AppendOptionTexts(member, variant.name + ".", texts);
                            });
  if (variant.name != variant.base) (*texts)[variant.name + ".base"] = variant.base;
}

}  // namespace viomc::estimators

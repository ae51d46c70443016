/// Estimator variants: a back-end run with other options under its own name, so that one sweep
/// runs an ablation on paired trials (docs/design.md section 8). "swf-k20=swf:swf.window-size=20"
/// is the smoother with a 20-state window called swf-k20; a back-end's own name ("swf") is the
/// variant of itself with no overrides.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "estimators/estimator_options.h"

namespace viomc::estimators {

/// A named back-end with option overrides.
struct Variant {
  std::string name;  ///< as --estimators, trials.csv and the report call it
  std::string base;  ///< one of EstimatorNames()
  /// "swf.window-size" -> "20", as on the command line, in the order given; each an option of
  /// the base's table.
  std::vector<std::pair<std::string, std::string>> overrides;

  /// The variant's options: `options` (the command line's, for every back-end) with the
  /// overrides applied through the base's option table. Throws core::InvalidInput("--variant
  /// NAME: ...") naming the option that is unknown, not the base's, ill-formed or out of range.
  EstimatorOptions Resolve(const EstimatorOptions& options) const;

  /// The definition as ParseVariant reads it: "NAME=BASE[:OPTION=VALUE,...]".
  std::string Definition() const;
};

/// Parses "NAME=BASE" or "NAME=BASE:OPTION=VALUE,OPTION=VALUE". NAME is lower-case letters,
/// digits, '-' and '_' starting with a letter, and not a back-end's name; BASE one of
/// EstimatorNames(); each OPTION an option of BASE written --BASE.OPTION on the command line
/// without the dashes, at most once. Throws core::InvalidInput("--variant 'TEXT': why").
Variant ParseVariant(std::string_view text);

/// The estimator called `name`: a back-end itself, or its definition in `definitions`. Throws
/// core::InvalidInput("--OPTION: unknown estimator ...") listing the valid names.
Variant FindVariant(const std::string& name, const std::vector<Variant>& definitions,
                    const char* option);

/// The estimators called `names` in a canonical order (each back-end in EstimatorNames() order,
/// followed by its variants by name), without repeats. A back-end's name is itself; any other
/// name must be defined in `definitions`, whose names must differ. Empty `names`: the default
/// back-ends (DefaultEstimatorNames()) and every definition. Throws core::InvalidInput naming --estimators or --variant.
std::vector<Variant> SelectVariants(const std::vector<std::string>& names,
                                    const std::vector<Variant>& definitions);

/// Adds what decides the variant's results to *texts, keyed by command-line name: for a
/// back-end's own name NAME.OPTION for every option of its table; for any other variant also
/// NAME.base (so the manifest records every variant's resolved options).
void AppendVariantTexts(const Variant& variant, const EstimatorOptions& resolved,
                        std::map<std::string, std::string>* texts);

}  // namespace viomc::estimators

/// Shared plumbing of the `viomc` sub-commands: Boost.Program_options parsing with --help and
/// --config INI files, and the errors that become one line and exit status 2.
#pragma once

#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/folders.h"
#include "core/option_table.h"

namespace viomc::experiments {

namespace po = boost::program_options;

/// One sub-command of `viomc`.
struct Command {
  const char* name;                                  ///< e.g. "simulate"
  const char* brief;                                 ///< one line for `viomc --help`
  int (*run)(const std::vector<std::string>& args);  ///< arguments after the sub-command name
};

/// All sub-commands, in the order `viomc --help` lists them.
const std::vector<Command>& Commands();

/// Parses args against `options` (plus --help and --config FILE, added here). Options given on
/// the command line win over those in the INI file. Returns false when --help was asked for (the
/// help is printed to stdout); throws core::InvalidInput naming the option on any error.
bool ParseCommandLine(const std::vector<std::string>& args, const std::string& usage,
                      const po::options_description& options, po::variables_map* vm,
                      const po::positional_options_description* positional = nullptr);

/// Adds every option of T::Table() as --PREFIX + name (with PREFIX "ekf.", the INI section [ekf]
/// reaches it too), bound to its field of *object. The default shown is the field's value as
/// core::OptionText writes it (0.1, not 0.10000000000000001). An enum option takes one of its
/// names; any other text throws core::InvalidInput("--NAME must be a, b or c (got 'x')").
template <class T>
void AddTableOptions(po::options_description* desc, T* object, const std::string& prefix = "") {
  auto add = desc->add_options();
  for (const core::Option<T>& option : T::Table()) {
    const std::string name = prefix + option.name, text = core::OptionText(option, *object);
    std::visit(
        [&](const auto& field) {
          if constexpr (std::is_member_object_pointer_v<std::decay_t<decltype(field)>>) {
            auto& value = object->*field;
            add(name.c_str(), po::value(&value)->default_value(value, text), option.help);
          } else {
            const std::string help =
                std::string(option.help) + (*option.help ? " " : "") + core::JoinNames(field.names);
            auto set = [object, field, name](const std::string& given) {
              const int value = core::FindName(field.names, given);
              if (value < 0) {
                throw core::InvalidInput("--" + core::NotANameMessage(name, field.names, given));
              }
              field.set(object, value);
            };
            add(name.c_str(), po::value<std::string>()->default_value(text)->notifier(set),
                help.c_str());
          }
        },
        option.field);
  }
}

/// Throws core::InvalidInput("--NAME: why") unless ok.
void Require(bool ok, const std::string& option, const std::string& why);

/// Creates the output folder DIR of a command atomically: the command writes into the returned
/// staging folder (a sibling of DIR), and Commit() renames it to DIR. Refuses (InvalidInput naming
/// `option`) when DIR exists and is not empty, or its parent cannot be written. The destructor
/// removes the staging folder and the parents it created unless committed, so a failed command
/// leaves nothing behind; staging folders that killed processes left for DIR are removed first.
class OutputFolder {
 public:
  OutputFolder(const std::string& dir, const std::string& option);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// The folder to write into until Commit().
  const std::string& staging() const { return staging_; }
  /// Moves the staging folder to its final name.
  void Commit();

 private:
  std::string dir_, staging_, created_parents_;
  core::FolderLock staging_lock_;
  bool committed_ = false;
};

}  // namespace viomc::experiments

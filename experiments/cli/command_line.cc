#include "experiments/cli/command_line.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <system_error>

#include "core/errors.h"
#include "core/folders.h"
#include "core/text_io.h"

namespace viomc::experiments {

namespace fs = std::filesystem;
using core::InvalidInput;

void Require(bool ok, const std::string& option, const std::string& why) {
  if (!ok) throw InvalidInput("--" + option + ": " + why);
}

bool ParseCommandLine(const std::vector<std::string>& args, const std::string& usage,
                      const po::options_description& options, po::variables_map* vm,
                      const po::positional_options_description* positional) {
  po::options_description generic("General");
  auto add_generic = generic.add_options();
  add_generic("help,h", "print this help and exit");
  add_generic("config", po::value<std::string>(), "read options from this INI file (key = value)");
  po::options_description all;
  all.add(generic).add(options);
  // Without a positional description Boost.Program_options drops stray words silently: collect
  // them in a hidden option and refuse them.
  po::options_description parsed;
  parsed.add(all);
  po::positional_options_description stray_words;
  if (!positional) {
    parsed.add_options()("stray-argument", po::value<std::vector<std::string>>(), "");
    stray_words.add("stray-argument", -1);
  }
  try {
    po::command_line_parser parser(args);
    parser.options(parsed);
    parser.positional(positional ? *positional : stray_words);
    po::store(parser.run(), *vm);
    if (vm->count("stray-argument")) {
      const auto words = (*vm)["stray-argument"].as<std::vector<std::string>>();
      throw InvalidInput("unexpected argument '" + core::Excerpt(words.front()) +
                         "' (every value belongs to an option, e.g. --out DIR)");
    }
    if (vm->count("help")) {
      std::cout << usage << "\n\n" << all << "\n";
      return false;
    }
    if (vm->count("config")) {
      const std::string path = (*vm)["config"].as<std::string>();
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) {
        throw InvalidInput("--config: '" + core::Excerpt(path) + "' is not a file");
      }
      std::ifstream in(path);
      if (!in || access(path.c_str(), R_OK) != 0) {
        throw InvalidInput("--config: cannot read '" + core::Excerpt(path) + "'");
      }
      po::store(po::parse_config_file(in, options, /*allow_unregistered=*/false), *vm);
    }
    po::notify(*vm);
  } catch (const po::error& e) {
    throw InvalidInput(e.what());
  }
  return true;
}

OutputFolder::OutputFolder(const std::string& dir, const std::string& option) {
  Require(!dir.empty(), option, "is required");
  dir_ = core::NormalFolderPath(dir);
  Require(!dir_.empty(), option, "'" + dir + "' names no folder");
  std::error_code ec;
  if (fs::exists(dir_, ec)) {
    Require(fs::is_directory(dir_, ec), option, "'" + dir + "' exists and is not a folder");
    Require(fs::is_empty(dir_, ec), option, "'" + dir + "' exists and is not empty");
  }
  created_parents_ = core::CreateParents(dir_);
  const fs::path parent = fs::path(dir_).parent_path();
  if (!fs::is_directory(parent, ec) || access(parent.c_str(), W_OK) != 0) {
    core::RemoveCreatedParents(dir_, created_parents_);
    Require(false, option, "cannot write into '" + parent.string() + "'");
  }
  core::RemoveStaleStaging(dir_);
  staging_ = core::StagingPath(dir_);
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_, ec);
  if (ec) {
    core::RemoveCreatedParents(dir_, created_parents_);
    Require(false, option, "cannot create '" + staging_ + "': " + ec.message());
  }
  staging_lock_.Lock(staging_);  // tells RemoveStaleStaging of other processes it is in use
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  staging_lock_.Unlock();
  fs::remove_all(staging_, ec);
  core::RemoveCreatedParents(dir_, created_parents_);
}

void OutputFolder::Commit() {
  std::error_code ec;
  if (fs::exists(dir_, ec)) fs::remove(dir_, ec);  // an empty folder, checked at construction
  fs::rename(staging_, dir_, ec);
  if (ec) throw core::IoError("cannot move '" + staging_ + "' to '" + dir_ + "': " + ec.message());
  staging_lock_.Unlock();
  committed_ = true;
}

}  // namespace viomc::experiments

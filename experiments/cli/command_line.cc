#include "experiments/cli/command_line.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <system_error>

#include "core/errors.h"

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
  try {
    po::command_line_parser parser(args);
    parser.options(all);
    if (positional) parser.positional(*positional);
    po::store(parser.run(), *vm);
    if (vm->count("help")) {
      std::cout << usage << "\n\n" << all << "\n";
      return false;
    }
    if (vm->count("config")) {
      const std::string path = (*vm)["config"].as<std::string>();
      std::ifstream in(path);
      if (!in) throw InvalidInput("--config: cannot read '" + path + "'");
      po::store(po::parse_config_file(in, options, /*allow_unregistered=*/false), *vm);
    }
    po::notify(*vm);
  } catch (const po::error& e) {
    throw InvalidInput(e.what());
  }
  return true;
}

OutputFolder::OutputFolder(const std::string& dir, const std::string& option) : dir_(dir) {
  Require(!dir.empty(), option, "is required");
  std::error_code ec;
  const fs::path target = fs::absolute(fs::path(dir), ec).lexically_normal();
  if (fs::exists(target, ec)) {
    Require(fs::is_directory(target, ec), option, "'" + dir + "' exists and is not a folder");
    Require(fs::is_empty(target, ec), option, "'" + dir + "' exists and is not empty");
  }
  fs::path parent = target.parent_path();
  fs::create_directories(parent, ec);
  Require(!ec && access(parent.c_str(), W_OK) == 0, option,
          "cannot write into '" + parent.string() + "'");
  staging_ = (parent / ("." + target.filename().string() + ".partial-" +
                        std::to_string(static_cast<long>(getpid()))))
                 .string();
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_, ec);
  Require(!ec, option, "cannot create '" + staging_ + "': " + ec.message());
  dir_ = target.string();
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputFolder::Commit() {
  std::error_code ec;
  if (fs::exists(dir_, ec)) fs::remove(dir_, ec);  // an empty folder, checked at construction
  fs::rename(staging_, dir_, ec);
  if (ec) throw core::IoError("cannot move '" + staging_ + "' to '" + dir_ + "': " + ec.message());
  committed_ = true;
}

}  // namespace viomc::experiments

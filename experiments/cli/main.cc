/// `viomc`: one program, one sub-command per task (docs/design.md section 9).
#include <glog/logging.h>

#include <iostream>
#include <string>
#include <vector>

#include "core/allocator.h"
#include "core/errors.h"
#include "core/text_io.h"
#include "experiments/cli/command_line.h"

namespace {

void PrintUsage(std::ostream& out) {
  out << "usage: viomc <command> [options]   (viomc <command> --help for its options)\n\n";
  for (const auto& c : viomc::experiments::Commands()) {
    out << "  " << c.name << std::string(12 - std::string(c.name).size(), ' ') << c.brief << "\n";
  }
}

std::string ValidNames() {
  std::string names;
  for (const auto& c : viomc::experiments::Commands()) {
    names += (names.empty() ? "" : ", ") + std::string(c.name);
  }
  return names;
}

/// An error as one line of at most ~500 characters, whatever input it quotes.
std::string OneLine(const char* what) { return viomc::core::Excerpt(what, 500); }

}  // namespace

int main(int argc, char** argv) {
  viomc::core::RetainFreedMemory();
  // Ceres logs through glog to stderr (a diverging smoother's solver warnings): a divergence is
  // a recorded result here, so only fatal messages may reach the terminal.
  FLAGS_minloglevel = google::GLOG_FATAL;
  if (argc < 2) {
    PrintUsage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(std::cout);
    return 0;
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : viomc::experiments::Commands()) {
    if (name != c.name) continue;
    try {
      return c.run(args);
    } catch (const viomc::core::InvalidInput& e) {
      std::cerr << "viomc " << name << ": " << OneLine(e.what()) << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "viomc " << name << ": error: " << OneLine(e.what()) << "\n";
      return 1;
    }
  }
  std::cerr << "viomc: unknown command '" << viomc::core::Excerpt(name)
            << "' (valid: " << ValidNames() << ")\n";
  return 2;
}

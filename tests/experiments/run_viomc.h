/// Runs the built `viomc` program from tests: its exit status, stdout and stderr.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "tests/testing/files.h"

#ifndef VIOMC_BINARY
#error "VIOMC_BINARY must name the viomc executable"
#endif

namespace viomc::testing {

/// What one run of viomc gave.
struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

/// A fresh path (not created) under a per-process temporary folder.
inline std::string TempPath(const std::string& name) {
  const auto base = std::filesystem::temp_directory_path() /
                    ("viomc_cli_" + std::to_string(static_cast<long>(getpid())));
  std::filesystem::create_directories(base);
  const auto path = base / name;
  std::filesystem::remove_all(path);
  return path.string();
}

/// Runs `viomc ARGS` through the shell (ARGS is shell text) and captures both streams.
inline RunResult RunViomc(const std::string& args) {
  const std::string out_file = TempPath("stdout.txt"), err_file = TempPath("stderr.txt");
  const std::string command = std::string(VIOMC_BINARY) + " " + args + " > " + out_file + " 2> " +
                              err_file + " < /dev/null";
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(out_file);
  r.err = ReadText(err_file);
  return r;
}

/// The words of `text` separated by white space (no quoting), as Spawn takes them.
inline std::vector<std::string> Words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

/// Starts `viomc ARGS...` in the background (stdout to /dev/null, stderr to `err_file`); returns
/// its pid. With a `gate` (the read end of a pipe) the child waits for one byte on it before it
/// starts viomc, so that several children can be let go at once.
inline pid_t Spawn(const std::vector<std::string>& args, const std::string& err_file,
                   int gate = -1) {
  const pid_t pid = fork();
  if (pid == 0) {
    char byte = 0;
    if (gate >= 0 && read(gate, &byte, 1) != 1) _exit(125);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(VIOMC_BINARY));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!freopen("/dev/null", "w", stdout) || !freopen(err_file.c_str(), "w", stderr)) _exit(126);
    execv(VIOMC_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace viomc::testing

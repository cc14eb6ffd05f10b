#pragma once
// Runs build/bin/adea (or adea-robot) as a user's script would, for the end-to-end tests.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace adea::test_support {

struct Outcome {
  int status;      // exit status, -1 if killed by a signal
  std::string out; // stdout and stderr together
};

// Any of build/bin's programs ("adea", "adea-robot").
inline Outcome run_program(const std::string& program, const std::string& args) {
  const std::string cmd = std::string(ADEA_BIN_DIR) + "/" + program + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe != nullptr && std::fgets(buf.data(), buf.size(), pipe) != nullptr) {
    out += buf.data();
  }
  const int status = pipe != nullptr ? pclose(pipe) : -1;
  return {status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

inline Outcome run_adea(const std::string& args) {
  return run_program("adea", args);
}

} // namespace adea::test_support

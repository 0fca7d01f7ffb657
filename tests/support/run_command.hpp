#pragma once
// Runs a program with arguments (no shell), capturing its standard output, standard error and exit status.
#include <string>
#include <vector>

namespace fayin::testing {

struct CommandOutput {
  int exit_code = -1;  // the process's exit status; 128 + signal when killed
  std::string out;
  std::string err;
};

CommandOutput run_command(const std::string& program, const std::vector<std::string>& args, const std::string& working_dir = "");

}  // namespace fayin::testing

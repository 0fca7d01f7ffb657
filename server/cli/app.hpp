#pragma once
// The `fayin` command line: subcommands, their options and --help, and the one place where an error
// becomes an exit status (0 success, 2 bad input, 1 a failure of the machine) and one line on stderr.
#include <iosfwd>

namespace fayin::cli {

int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace fayin::cli

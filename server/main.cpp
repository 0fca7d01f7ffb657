#include <iostream>

#include "cli/app.hpp"

int main(int argc, char** argv) { return fayin::cli::run(argc, argv, std::cout, std::cerr); }

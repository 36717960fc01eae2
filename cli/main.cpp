#include "cli/cli.hpp"

int main(int argc, char** argv) { return gaintune::cli::run(argc, argv); }

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"vantage: plan depth-camera layouts and run the fused tracker"};
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}

// futureloc version: the program's version and the libraries it is built on.
#include <cstdio>

#include "app/cli.h"
#include "eval/module_info.h"

#ifndef FUTURELOC_VERSION
#define FUTURELOC_VERSION "unknown"
#endif

namespace futureloc::app {

void RegisterVersionCommand(CLI::App& app, Action& action) {
  CLI::App* version = app.add_subcommand("version", "print the version and the libraries futureloc is built on");
  version->callback(
      [&action] { action = [] { std::printf("futureloc %s\n%s", FUTURELOC_VERSION, eval::BuildReport().c_str()); }; });
}

}  // namespace futureloc::app

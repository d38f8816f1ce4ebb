// troupe: full-body character animation from low-dimensional input.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <exception>

#include "app/commands.h"
#include "base/error.h"

int main(int argc, char** argv) {
  CLI::App app{
      "troupe: motion-capture tools for performance animation and crowd editing.\n"
      "Lengths are in the file's units (centimetres in the shared Bandai data); Y is up."};
  app.set_version_flag("--version", "troupe 0.1.0");
  app.require_subcommand(1);
  troupe::app::register_info(app);
  troupe::app::register_convert(app);
  troupe::app::register_data(app);
  troupe::app::register_perf(app);
  troupe::app::register_crowd(app);
  troupe::app::register_edit(app);
  troupe::app::register_view(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end here too (status 0); every mistake on the
    // command line is an error like any other: the prefix, the message, status 1.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    fmt::print(stderr, "troupe: error: {}\nRun with --help for more information.\n", e.what());
    return 1;
  } catch (const troupe::base::Error& e) {
    fmt::print(stderr, "troupe: error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "troupe: error: {}\n", e.what());
    return 1;
  }
  return 0;
}

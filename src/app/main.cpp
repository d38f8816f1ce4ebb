// troupe: full-body character animation from low-dimensional input.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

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
    return app.exit(e);
  } catch (const troupe::base::Error& e) {
    fmt::print(stderr, "troupe: error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "troupe: error: {}\n", e.what());
    return 1;
  }
  return 0;
}

// glider-ident: identification of the hydrodynamic parameters (paper section 4) and of the
// steady-flight model from flight logs.
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"glider-ident: added mass from geometry, force/moment coefficients from CFD or tow "
               "tables, and the flight model from flight logs"};
  app.require_subcommand(1);
  glider::ident::add_added_mass_command(app);
  glider::ident::add_coefficients_command(app);
  glider::ident::add_flight_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; every usage error (missing or unknown option, bad value) is bad
    // input like any other: exit 2.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "glider-ident: error: " << e.what() << "\n";
    return 2;
  }
  // Standard output checked to the end (`glider-ident ... > /dev/full` must not exit 0).
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "glider-ident: error: writing to standard output failed\n";
    return 1;
  }
  return 0;
}

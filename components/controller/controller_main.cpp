// wmr-controller: the controller server on the bus; see controller_app.hpp.
#include <CLI/CLI.hpp>

#include "controller_app.hpp"
#include "wmr/config/cli_checks.hpp"

int wmr::controller_app::main(int argc, char** argv) {
  wmr::controller_app::ControllerOptions o;
  return wmr::component::run_main(
      "controller", argc, argv,
      [&](CLI::App& app) {
        wmr::component::add_initial_pose_option(app, o.initial_pose);
        app.add_option("--input-timeout", o.input_timeout_s,
                       "lockstep: s to wait for a task, pose or reference (0: forever)")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
      },
      [&](wmr::component::Context& ctx) { return wmr::controller_app::run(ctx, o); },
      {.several = true, .fleet = true});
}

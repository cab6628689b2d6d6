// wmr-odometry: dead reckoning on the bus; see odometry_app.hpp.
#include <CLI/CLI.hpp>

#include "odometry_app.hpp"

int wmr::odometry_app::main(int argc, char** argv) {
  wmr::odometry_app::OdometryOptions o;
  return wmr::component::run_main(
      "odometry", argc, argv,
      [&](CLI::App& app) {
        wmr::component::add_initial_pose_option(app, o.initial_pose);
        app.add_option("--state-file", o.state_file,
                       "the newest estimate, replaced at every pose; a restart goes on from it");
      },
      [&](wmr::component::Context& ctx) { return wmr::odometry_app::run(ctx, o); },
      {.fleet = true});
}

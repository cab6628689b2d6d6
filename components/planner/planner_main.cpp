// wmr-planner: reference trajectories on the bus; see planner_app.hpp.
#include "planner_app.hpp"

int wmr::planner_app::main(int argc, char** argv) {
  return wmr::component::run_main(
      "planner", argc, argv, {},
      [](wmr::component::Context& ctx) { return wmr::planner_app::run(ctx); }, {.fleet = true});
}

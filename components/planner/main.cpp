// wmr-planner: see planner_app.hpp.
#include "planner_app.hpp"

int main(int argc, char** argv) {
  return wmr::planner_app::main(argc, argv);
}

// wmr-robot: see robot_app.hpp.
#include "robot_app.hpp"

int main(int argc, char** argv) {
  return wmr::robot_app::main(argc, argv);
}

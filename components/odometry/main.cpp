// wmr-odometry: see odometry_app.hpp.
#include "odometry_app.hpp"

int main(int argc, char** argv) {
  return wmr::odometry_app::main(argc, argv);
}

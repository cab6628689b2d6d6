// wmr-controller: see controller_app.hpp.
#include "controller_app.hpp"

int main(int argc, char** argv) {
  return wmr::controller_app::main(argc, argv);
}

// wmr-supervisor: see supervisor.hpp.
#include "supervisor.hpp"

int main(int argc, char** argv) {
  return wmr::supervisor::main(argc, argv);
}

// wmr-recorder: see recorder_app.hpp.
#include "recorder_app.hpp"

int main(int argc, char** argv) {
  return wmr::recorder_app::main(argc, argv);
}

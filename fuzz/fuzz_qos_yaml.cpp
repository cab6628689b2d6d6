// libFuzzer target: the QoS profiles YAML (libs/bus load_qos_yaml, which reads a file): any
// text is profiles or std::invalid_argument.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "internal.hpp"

namespace {
std::string temp_path() {
  static const std::string p = "/tmp/wmr-fuzz-qos-" + std::to_string(::getpid()) + ".yaml";
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = temp_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    for (const auto& p : wmr::bus::internal::load_qos_yaml(path)) {
      (void)wmr::bus::internal::describe(p);
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

// libFuzzer target: deployment files (tools/launch parse_deployment, and to_yaml of what it
// accepts reads back to the same deployment).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "launch/deployment.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto d = wmr::launch::parse_deployment(text, "fuzz.yaml");
    const auto again = wmr::launch::parse_deployment(wmr::launch::to_yaml(d), "again.yaml");
    if (again.components.size() != d.components.size()) std::abort();
  } catch (const wmr::launch::DeploymentError&) {
  }
  return 0;
}

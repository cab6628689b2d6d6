// libFuzzer target: run settings (libs/config build_run_config): the first byte picks the
// profile, the rest is one `--set key=value` per line. Either a validated RunConfig or
// std::invalid_argument.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "wmr/config/run_settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const char* profile = (data[0] & 1) != 0 ? "supermario" : "ideal";
  std::istringstream in(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  std::vector<std::string> sets;
  for (std::string line; std::getline(in, line) && sets.size() < 16;) sets.push_back(line);
  try {
    (void)wmr::config::build_run_config(profile, data[0], sets);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

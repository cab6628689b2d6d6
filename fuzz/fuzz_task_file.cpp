// libFuzzer target: task files (libs/config parse_task). Any text is either a plan or a
// TaskFileError; nothing else may escape, crash or trip the sanitizers.
#include <cstddef>
#include <cstdint>
#include <string>

#include "wmr/config/task_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)wmr::config::parse_task(text, "fuzz.yaml");
  } catch (const wmr::config::TaskFileError&) {
  }
  return 0;
}

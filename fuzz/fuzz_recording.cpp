// libFuzzer target: a crafted recording (libs/telemetry): the bytes are written as FILE.db, then
// opened, every topic read as its message type, the gaps listed and everything exported as CSV.
// Anything but a RecordingError escaping, a crash, a sanitizer report or a file written outside
// the export directory is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include "wmr/bus/messages.hpp"
#include "wmr/telemetry/reader.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path& work_dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / ("wmr-fuzz-rec-" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

template <std::size_t I = 0>
void read_as_its_type(const wmr::telemetry::Recording& rec, const wmr::telemetry::TopicSummary& s) {
  if constexpr (I < std::tuple_size_v<wmr::bus::AllMessages>) {
    using T = std::tuple_element_t<I, wmr::bus::AllMessages>;
    if (s.type == T::kTypeName) {
      (void)rec.read<T>(s.robot, s.topic);
      return;
    }
    read_as_its_type<I + 1>(rec, s);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path dir = work_dir();
  const fs::path db = dir / "in.db";
  const fs::path out = dir / "csv";
  std::error_code ec;
  fs::remove_all(out, ec);
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(db.string() + suffix, ec);
  {
    std::ofstream f(db, std::ios::binary);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const auto rec = wmr::telemetry::Recording::open(db);
    for (const auto& s : rec.topics()) {
      try {
        read_as_its_type(rec, s);
      } catch (const wmr::telemetry::RecordingError&) {
      }
    }
    (void)rec.gaps();
    for (const auto& f : wmr::telemetry::export_csv(rec, out)) {
      const auto rel = fs::weakly_canonical(f).lexically_relative(fs::weakly_canonical(out));
      if (rel.empty() || *rel.begin() == "..") std::abort();  // written outside the export dir
    }
  } catch (const wmr::telemetry::RecordingError&) {
  }
  return 0;
}

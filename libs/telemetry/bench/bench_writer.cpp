// The recording writer alone: samples per second it appends and commits (no DDS).
//   tools/wmr bench telemetry
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "wmr/telemetry/writer.hpp"

namespace {

namespace fs = std::filesystem;
using namespace wmr;

/// Appends control_state samples (the widest per-period type) and commits them.
void BM_AppendAndCommit(benchmark::State& state) {
  const fs::path file =
      fs::temp_directory_path() / ("wmr_bench_" + std::to_string(::getpid()) + ".db");
  fs::remove(file);
  {
    telemetry::RecordingWriter w(file, {});
    const auto id = w.add_topic(
        telemetry::topic_spec<bus::ControlState>("mario", "control_state", "telemetry"));
    bus::ControlState cs;
    cs.robot = "mario";
    cs.law = "dfl";
    std::uint32_t k = 0;
    for (auto _ : state) {
      cs.seq = k++;
      cs.e1 = 1e-3 * k;
      w.append_message(id, k, cs);
      if (k % 1000 == 0) w.flush();
    }
    w.close();
  }
  state.SetItemsProcessed(state.iterations());
  for (const auto& p : {file, fs::path(file.string() + "-wal"), fs::path(file.string() + "-shm")})
    fs::remove(p);
}
BENCHMARK(BM_AppendAndCommit)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

// wmr-recording: looks into a recording and exports it (docs/TELEMETRY.md).
//
//   wmr-recording info FILE.db            metadata, topics (samples, seq gaps), where the gaps are
//   wmr-recording export FILE.db --csv DIR [--topics a,robot/b]   one CSV per topic
//   wmr-recording export FILE.db --mcap OUT.mcap [--topics ...] [--force]   MCAP (Foxglove, ...)
//
// Exit code: 0 done, 2 bad input (not a recording, truncated file, unknown topic).

#include <CLI/CLI.hpp>
#include <chrono>
#include <iomanip>
#include <iostream>

#include "wmr/telemetry/mcap.hpp"
#include "wmr/telemetry/reader.hpp"

namespace {

namespace telemetry = wmr::telemetry;

int info(const std::string& file) {
  const auto rec = telemetry::Recording::open(file);
  std::cout << file << " (" << rec.parts().size() << " part" << (rec.parts().size() == 1 ? "" : "s")
            << ")\n";
  for (const auto& [k, v] : rec.metadata()) {
    if (k == "task_yaml") continue;  // long: `wmr-recording export` writes it
    std::cout << "  " << std::left << std::setw(14) << k << " " << v << "\n";
  }
  std::cout << "\n  " << std::left << std::setw(26) << "topic" << std::setw(28) << "type"
            << std::setw(11) << "qos" << std::right << std::setw(9) << "samples" << std::setw(9)
            << "seq_gaps" << std::setw(8) << "reorder"
            << "\n";
  std::uint64_t gaps = 0;
  for (const auto& t : rec.topics()) {
    std::cout << "  " << std::left << std::setw(26) << t.table << std::setw(28) << t.type
              << std::setw(11) << t.qos << std::right << std::setw(9) << t.samples << std::setw(9)
              << t.seq_gaps << std::setw(8) << t.out_of_order << "\n";
    gaps += t.seq_gaps;
  }
  if (gaps == 0) {
    std::cout << "\n  no sample lost\n";
  } else {
    std::cout << "\n  " << gaps << " samples lost:\n";
    for (const auto& g : rec.gaps()) {
      std::cout << "    " << g.table << ": " << g.missing << " after seq " << g.after_seq
                << " (next " << g.next_seq << ")\n";
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmr-recording: look into a recording, export it"};
  app.require_subcommand(1);
  std::string file, csv_dir, mcap_file;
  bool force = false;
  std::vector<std::string> topics;
  auto* info_cmd = app.add_subcommand("info", "metadata, topics, sample counts and gaps");
  info_cmd->add_option("file", file, "the recording (FILE.db)")->required();
  auto* export_cmd = app.add_subcommand("export", "one CSV file per topic");
  export_cmd->add_option("file", file, "the recording (FILE.db)")->required();
  auto* csv_opt = export_cmd->add_option("--csv", csv_dir,
                                         "write DIR/<robot>/<topic>.csv and DIR/metadata.csv");
  auto* mcap_opt = export_cmd->add_option(
      "--mcap", mcap_file, "write one MCAP file (omgidl schemas, cdr messages; docs/TELEMETRY.md)");
  export_cmd->add_flag("--force", force, "--mcap: replace an existing file");
  csv_opt->excludes(mcap_opt);
  export_cmd->add_option("--topics", topics, "topic or robot/topic (default: all)")->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  if (export_cmd->parsed() && csv_dir.empty() && mcap_file.empty()) {
    std::cerr << "wmr-recording export: give --csv DIR or --mcap OUT.mcap\n";
    return 2;
  }
  try {
    if (info_cmd->parsed()) return info(file);
    if (!mcap_file.empty()) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto r =
          telemetry::export_mcap(telemetry::Recording::open(file), mcap_file, topics, force);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cout << "wrote " << mcap_file << ": " << r.messages << " messages on " << r.channels
                << " channels, " << r.bytes << " bytes in " << s << " s ("
                << static_cast<std::uint64_t>(static_cast<double>(r.messages) / s)
                << " messages/s, " << static_cast<double>(r.bytes) / 1e6 / s << " MB/s)\n";
      return 0;
    }
    const auto files = telemetry::export_csv(telemetry::Recording::open(file), csv_dir, topics);
    std::cout << "wrote " << files.size() << " files into " << csv_dir << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "wmr-recording: " << e.what() << "\n";
    return 2;
  }
}

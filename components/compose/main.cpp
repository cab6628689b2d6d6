// wmr-compose: several components in one process, sharing one participant with intra-process
// delivery (bus::ParticipantOptions::intra_process): a sample goes from writer to reader as the
// plain struct, in the writer's thread, without serialization or a network hop; DDS carries what
// the other processes read and write. Nothing in the components changes: each runs its own main
// (the one of wmr-<name>) on its own thread with its own command line.
//
//   wmr-compose [--exit-with COMPONENT] COMPONENT [ARGS...] [-- COMPONENT [ARGS...]]...
//   e.g. wmr-compose odometry --mode lockstep -- planner --mode lockstep -- controller --mode
//   lockstep
//
// COMPONENT: robot, odometry, planner, controller, supervisor, recorder. A SIGINT/SIGTERM stops
// them all. The process ends when every component has ended. The end of the supervisor (the end
// of the task), or of the --exit-with component (the deployment's exit_with), stops the others,
// as the launcher stops the other processes; so does any component that ends with a non-zero
// code. Exit code: without --exit-with, the largest of theirs; with it, the largest of that
// component's, of those that failed before the run's end, and of those that failed hard (2 or
// more) when stopped by it.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "controller_app.hpp"
#include "odometry_app.hpp"
#include "planner_app.hpp"
#include "recorder_app.hpp"
#include "robot_app.hpp"
#include "supervisor.hpp"
#include "wmr/component/component.hpp"

namespace {

struct Known {
  std::string_view name;
  int (*main)(int, char**);
};
constexpr Known kComponents[] = {
    {"robot", wmr::robot_app::main},       {"odometry", wmr::odometry_app::main},
    {"planner", wmr::planner_app::main},   {"controller", wmr::controller_app::main},
    {"supervisor", wmr::supervisor::main}, {"recorder", wmr::recorder_app::main},
};

std::string known_names() {
  std::string s;
  for (const auto& k : kComponents) s += (s.empty() ? "" : ", ") + std::string(k.name);
  return s;
}

struct Member {
  const Known* kind = nullptr;
  std::vector<std::string> args;  ///< argv[0] = "wmr-<name>"
  int rc = 0;
  bool before_end = false;  ///< it ended before the run's end was requested
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fprintf(argc < 2 ? stderr : stdout,
                 "wmr-compose: several components in one process, with intra-process delivery\n"
                 "usage: wmr-compose [--exit-with COMPONENT] COMPONENT [ARGS...] "
                 "[-- COMPONENT [ARGS...]]...\n"
                 "COMPONENT: %s; ARGS: its own options (wmr-COMPONENT --help)\n",
                 known_names().c_str());
    return argc < 2 ? 2 : 0;
  }
  std::vector<Member> members;
  bool start = true;
  std::string_view ends_all = "supervisor";
  const bool exit_with = argc > 2 && std::strcmp(argv[1], "--exit-with") == 0;
  if (exit_with) ends_all = argv[2];
  for (int i = exit_with ? 3 : 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--") {
      if (start) {
        std::fprintf(stderr, "wmr-compose: argument %d: '--' with no component before it\n", i);
        return 2;
      }
      start = true;
      continue;
    }
    if (start) {
      const Known* kind = nullptr;
      for (const auto& k : kComponents) kind = k.name == a ? &k : kind;
      if (kind == nullptr) {
        std::fprintf(stderr,
                     "wmr-compose: argument %d: unknown component '%s'; expected one of: %s\n", i,
                     argv[i], known_names().c_str());
        return 2;
      }
      for (const auto& m : members) {
        if (m.kind == kind) {
          std::fprintf(stderr,
                       "wmr-compose: '%s' twice: a component runs once per process (the "
                       "controller serves several robots with --robot)\n",
                       argv[i]);
          return 2;
        }
      }
      members.push_back({kind, {"wmr-" + std::string(a)}, 0});
      start = false;
      continue;
    }
    members.back().args.emplace_back(a);
  }
  if (std::none_of(std::begin(kComponents), std::end(kComponents),
                   [&](const Known& k) { return k.name == ends_all; })) {
    std::fprintf(stderr, "wmr-compose: --exit-with '%s': expected one of: %s\n",
                 std::string(ends_all).c_str(), known_names().c_str());
    return 2;
  }
  if (members.empty()) {
    std::fprintf(stderr, "wmr-compose: no component given; expected one of: %s\n",
                 known_names().c_str());
    return 2;
  }
  if (start) {
    std::fprintf(stderr, "wmr-compose: a '--' at the end, with no component after it\n");
    return 2;
  }
  wmr::component::install_stop_handlers();
  wmr::component::enable_composition();
  std::vector<std::thread> threads;
  threads.reserve(members.size());
  for (auto& m : members) {
    threads.emplace_back([&m, ends_all] {
      std::vector<char*> av;
      for (auto& s : m.args) av.push_back(s.data());
      av.push_back(nullptr);
      m.rc = m.kind->main(static_cast<int>(m.args.size()), av.data());
      // Ended on its own, not stopped by the end of the run (or a signal).
      m.before_end = !wmr::component::stop_requested();
      if (m.rc != 0 || m.kind->name == ends_all) wmr::component::request_stop();
    });
  }
  int rc = 0;
  for (std::size_t i = 0; i < threads.size(); ++i) {
    threads[i].join();
    const Member& m = members[i];
    // A member that failed before the end counts; one stopped by the end only if it failed hard.
    const bool counts =
        !exit_with || m.kind->name == ends_all || m.rc >= 2 || (m.before_end && m.rc != 0);
    if (counts) rc = std::max(rc, m.rc);
  }
  return rc;
}

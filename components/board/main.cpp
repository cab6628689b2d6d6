// wmr-board: SuperMARIO's wheel boards and radio modem as a program speaking docs/PROTOCOL.md on
// a tty (see board_app.hpp).
//
//   wmr-board [--link PATH | --device PATH] [--baud 4800] [--profile supermario|ideal] [--seed N]
//             [--initial-pose X,Y,TH] [--watchdog-s 0.15] [--period-s 0.05] [--trace FILE]
//             [--exit-after S] [--lockstep]
//             [--fault-seed N] [--drop-bytes P] [--flip-bits P] [--noise-bursts R]
//             [--dead-at T --dead-for D] [--reboot-at T] [--unplug-at T --unplug-for D]
//
// Prints `wmr-board: pty <slave path>` on stdout for every pty it makes; logs go to stderr.
// Exit code: 0 after --exit-after or SIGINT/SIGTERM, 1 when the tty fails, 2 for bad options.

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <limits>
#include <system_error>

#include "board_app.hpp"
#include "wmr/config/cli_checks.hpp"
#include "wmr/config/pose_text.hpp"
#include "wmr/config/task_file.hpp"

int main(int argc, char** argv) {
  CLI::App app{"wmr-board: SuperMARIO's wheel boards and radio modem on a tty (docs/PROTOCOL.md)"};
  wmr::board_app::BoardOptions o;
  std::string pose = "0,0,0";
  double dead_at = 0.0;
  double reboot_at = 0.0;
  double unplug_at = 0.0;
  wmr::board_app::Faults& f = o.faults;

  app.add_option("--link", o.link,
                 "keep a symlink PATH -> the pty's slave (updated, removed at exit)");
  app.add_option("--device", o.device, "open this existing tty instead of making a pty");
  app.add_option("--baud", o.baud, "bit rate of the line")
      ->capture_default_str()
      ->transform(wmr::config::cli::integer(1, 4000000));
  app.add_option("--profile", o.profile, "robot profile: supermario | ideal")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the emulator (and of the lockstep radio model)")
      ->capture_default_str()
      ->transform(wmr::config::cli::integer(0, UINT64_MAX));
  auto* pose_opt = app.add_option("--initial-pose", pose, "initial posture x,y,theta (m, m, rad)")
                       ->capture_default_str();
  std::string pose_from;
  app.add_option("--initial-pose-from", pose_from,
                 "the initial posture of this task file (its initial_pose)")
      ->excludes(pose_opt);
  app.add_option("--set", o.sets,
                 "run configuration key=value, as the components take it (robot.*, period_s; "
                 "repeatable)");
  app.add_option("--watchdog-s", o.watchdog_s,
                 "the board stops its wheels when no valid command came for this long (0: off)")
      ->capture_default_str()
      ->check(wmr::config::cli::seconds());
  app.add_option("--period-s", o.period_s,
                 "control period: one report each, a multiple of T_c (default: the run "
                 "configuration's, 0.05 s)")
      ->check(wmr::config::cli::number(0, 1, "s"));
  app.add_option("--trace", o.trace, "write one JSON object per period to FILE (JSON Lines)");
  app.add_option("--exit-after", o.exit_after_s, "exit after S seconds (0: run until a signal)")
      ->capture_default_str()
      ->check(wmr::config::cli::seconds());
  app.add_flag("--lockstep", o.lockstep,
               "clocked by frames: one report, then wait for one command frame, per period");
  app.add_option("--fault-seed", f.seed, "seed of the faults")
      ->capture_default_str()
      ->transform(wmr::config::cli::integer(0, UINT64_MAX));
  app.add_option("--drop-bytes", f.drop_bytes, "probability that a byte sent or received is lost")
      ->capture_default_str()
      ->check(wmr::config::cli::number(0, 1));
  app.add_option("--flip-bits", f.flip_bits, "probability that a byte sent gets a bit flipped")
      ->capture_default_str()
      ->check(wmr::config::cli::number(0, 1));
  app.add_option("--noise-bursts", f.noise_bursts,
                 "bursts a second of 3-12 random bytes in the outgoing stream")
      ->capture_default_str()
      ->check(wmr::config::cli::number(0, 1000, "bursts/s"));
  auto* dead = app.add_option("--dead-at", dead_at, "the radio is dead from T s after the start")
                   ->check(wmr::config::cli::seconds());
  app.add_option("--dead-for", f.dead_for_s, "... for D s (nothing sent, everything received lost)")
      ->check(wmr::config::cli::seconds());
  auto* reboot = app.add_option("--reboot-at", reboot_at, "the board reboots at T s")
                     ->check(wmr::config::cli::seconds());
  auto* unplug = app.add_option("--unplug-at", unplug_at, "pty: close the master at T s ...")
                     ->check(wmr::config::cli::seconds());
  app.add_option("--unplug-for", f.unplug_for_s, "... and make a new pty D s later")
      ->check(wmr::config::cli::seconds());

  try {
    app.parse(argc, argv);
  } catch (const CLI::ConversionError& e) {
    // CLI11 names the option and the value; add what was expected.
    std::string expected = "see --help";
    for (const CLI::Option* opt : app.get_options()) {
      const std::string name = opt->get_name();
      if (std::string(e.what()).find(name + " ") != std::string::npos) {
        expected = "expected " + opt->get_type_name() + " (" + opt->get_description() + ")";
      }
    }
    std::cerr << "wmr-board: " << e.what() << ": " << expected << "\n";
    return 2;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (dead->count() > 0) f.dead_at_s = dead_at;
    if (reboot->count() > 0) f.reboot_at_s = reboot_at;
    if (unplug->count() > 0) f.unplug_at_s = unplug_at;
    if (!pose_from.empty()) {
      o.initial_pose = wmr::config::load_task_file(pose_from).initial_pose;
    } else {
      try {
        o.initial_pose = wmr::config::parse_pose(pose);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--initial-") + e.what());  // --initial-pose '…'
      }
    }
    wmr::board_app::validate(o);
  } catch (const std::exception& e) {
    std::cerr << "wmr-board: " << e.what() << "\n";
    return 2;
  }
  try {
    return wmr::board_app::run(o);
  } catch (const std::invalid_argument& e) {
    std::cerr << "wmr-board: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "wmr-board: " << e.what() << "\n";
    return 1;
  }
}

// wmr-robot --driver emulator: the robot (emulated SuperMARIO) on the bus; see robot_app.hpp.
#include <CLI/CLI.hpp>

#include "robot_app.hpp"
#include "wmr/config/cli_checks.hpp"

int wmr::robot_app::main(int argc, char** argv) {
  wmr::robot_app::RobotOptions o;
  return wmr::component::run_main(
      "robot", argc, argv,
      [&](CLI::App& app) {
        app.add_option("--driver", o.driver,
                       "emulator (the SuperMARIO model behind the radio model) or serial (the "
                       "wheel boards on --device: docs/DRIVERS.md)")
            ->capture_default_str()
            ->check(CLI::Validator([](std::string& d) { return wmr::robot_app::check_driver(d); },
                                   "DRIVER"));
        app.add_option(
            "--device", o.device,
            "serial: the tty of the boards' radio modem (/dev/ttyUSB0, a wmr-board pty)");
        app.add_option("--baud", o.baud, "serial: bit/s, a standard rate")
            ->capture_default_str()
            ->check(CLI::PositiveNumber)
            ->transform(wmr::config::cli::integer(1, 4000000));
        app.add_flag("--reconnect", o.reconnect,
                     "serial: reopen a lost device with backoff and resume when the boards answer");
        app.add_option("--silence-timeout", o.silence_timeout_s,
                       "serial: s without a valid frame before the link is down")
            ->capture_default_str()
            ->check(CLI::PositiveNumber)
            ->check(wmr::config::cli::number(0.001, 3600, "s"));
        wmr::component::add_initial_pose_option(app, o.initial_pose);
        app.add_flag("--wait-readers", o.wait_readers,
                     "real time: wait for --wait-for clock and --wait-for-encoders readers and a "
                     "wheel_cmd writer before period 0 (lockstep always waits)");
        app.add_option("--wait-for", o.wait_clock_readers,
                       "clock readers to match before period 0 (controller, planner, "
                       "recorder, ...)")
            ->capture_default_str()
            ->transform(wmr::config::cli::integer(0, 64));
        app.add_option("--wait-for-encoders", o.wait_encoder_readers,
                       "encoder readers to match before period 0")
            ->capture_default_str()
            ->transform(wmr::config::cli::integer(0, 64));
        app.add_option("--match-timeout", o.match_timeout_s, "s to wait for the readers")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
        app.add_option("--command-timeout", o.command_timeout_s,
                       "lockstep: s to wait for a wheel command before giving up (0: forever)")
            ->capture_default_str()
            ->check(wmr::config::cli::seconds());
        app.add_option("--max-periods", o.max_periods, "stop after this many periods (0: none)")
            ->capture_default_str()
            ->transform(wmr::config::cli::integer(0, 4294967295u));
        app.add_option("--max-served-periods", o.max_served_periods,
                       "realtime: stop this many periods after the first accepted command (0: "
                       "none)")
            ->capture_default_str()
            ->transform(wmr::config::cli::integer(0, 4294967295u));
        app.add_flag("--resume", o.resume,
                     "realtime: replace a robot process mid-deployment: continue the period "
                     "numbering after the odometry's last pose (waits --match-timeout for it)");
        app.add_option("--report-every-s", o.report_every_s,
                       "real time: write --report also every S s, with that window's latencies")
            ->check(wmr::config::cli::seconds());
        app.add_option("--report", o.report_file,
                       "write the guard's counters, latency and jitter as JSON to FILE at exit");
      },
      [&](wmr::component::Context& ctx) { return wmr::robot_app::run(ctx, o); }, {.fleet = true});
}

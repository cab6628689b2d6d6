#pragma once
/// @file wmr-recorder: every topic of the run into a recording (recorder_main.cpp says how;
/// docs/TELEMETRY.md).

namespace wmr::recorder_app {

/// The process's main (wmr-recorder, or one thread of wmr-compose): parses `argv` and records
/// until SIGINT/SIGTERM (or the end of a lockstep run). Exit code 1: the recording is incomplete.
int main(int argc, char** argv);

}  // namespace wmr::recorder_app

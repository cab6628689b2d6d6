# QoS profiles of the wmr bus for the cyclonedds backend, loaded by name.
#
# Cyclone DDS 0.10 (C API) has no XML QoS profiles, so the bus reads this file and applies it with
# dds_qset_*. It says the same as fastdds_profiles.xml (the test bus_qos_files_agree compares the
# two files policy by policy): change both together. Participant, transport and discovery
# settings are in deploy/dds/ (loopback-only by default).
#
# Keys per profile (omitted = DDS default): reliability best_effort|reliable; history
# keep_last|keep_all; depth; durability volatile|transient_local; deadline_ms, lifespan_ms,
# lease_ms: milliseconds or "infinite"; liveliness automatic|manual_by_participant|manual_by_topic;
# flow_controller {bytes_per_period, period_ms} (writers only; Fast DDS only: the cyclonedds
# backend refuses a writer with it rather than ignore the budget).
version: 1
profiles:
  # Best effort, keep last 1: a stale command is dropped, never queued. Deadline 75 ms = 1.5 T_s:
  # a missed 50 ms cycle is seen. Lifespan 100 ms = 2 T_s: no command older than that is applied.
  radio:
    reliability: best_effort
    history: keep_last
    depth: 1
    durability: volatile
    deadline_ms: 75
    lifespan_ms: 100
    liveliness: automatic
    lease_ms: infinite
  # radio + the 4800 bit/s budget (480 B/s with 8N1): 240 B per 500 ms.
  radio_flow:
    reliability: best_effort
    history: keep_last
    depth: 1
    durability: volatile
    deadline_ms: 75
    lifespan_ms: 100
    liveliness: automatic
    lease_ms: infinite
    flow_controller: {bytes_per_period: 240, period_ms: 500}
  # Reliable, keep last 1, transient local: a late or restarted process gets the latest value.
  state:
    reliability: reliable
    history: keep_last
    depth: 1
    durability: transient_local
    deadline_ms: infinite
    lifespan_ms: infinite
    liveliness: automatic
    lease_ms: 1000
  # Reliable, keep last 64, transient local: tasks and their status are never lost.
  command:
    reliability: reliable
    history: keep_last
    depth: 64
    durability: transient_local
    deadline_ms: infinite
    lifespan_ms: infinite
    liveliness: automatic
    lease_ms: 1000
  # Reliable, keep last 200 (10 s at 20 Hz): the recorder loses nothing at nominal rates.
  telemetry:
    reliability: reliable
    history: keep_last
    depth: 200
    durability: volatile
    deadline_ms: infinite
    lifespan_ms: infinite
    liveliness: automatic
    lease_ms: infinite
  # Reliable, keep all, transient local, no deadline or lifespan: every per-period topic in lockstep
  # mode. Nothing is dropped (a lost command stalls the handshake, a lost sample leaves the recording
  # incomplete); a slow reader slows the run instead; a reader matched a moment late still gets the
  # first samples. The radio is modelled in the emulator.
  lockstep:
    reliability: reliable
    history: keep_all
    durability: transient_local
    deadline_ms: infinite
    lifespan_ms: infinite
    liveliness: automatic
    lease_ms: infinite
  # What a live tool (wmr topic echo/hz) reads with: best effort, keep last 16, volatile, no deadline,
  # lease infinite: matches every writer of every profile and never slows one down.
  monitor:
    reliability: best_effort
    history: keep_last
    depth: 16
    durability: volatile
    deadline_ms: infinite
    lifespan_ms: infinite
    liveliness: automatic
    lease_ms: infinite
  # Reliable, keep last 1, transient local, no deadline, lease infinite: matches every reliable
  # transient-local writer (state, command, lockstep) and gets its newest sample at once.
  monitor_latched:
    reliability: reliable
    history: keep_last
    depth: 1
    durability: transient_local
    deadline_ms: infinite
    lifespan_ms: infinite
    liveliness: automatic
    lease_ms: infinite

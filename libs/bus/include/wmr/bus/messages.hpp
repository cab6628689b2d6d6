#pragma once
/// @file The plain C++ form of every topic type in `idl/`: one struct per IDL struct, field for
/// field, in the same order and with the same units, generated at build time from the IDL by
/// libs/bus/msggen/msggen.py into `wmr/bus/messages_gen.hpp` (with the field tables, MessageKind,
/// AllMessages, dispatch and to_string of every enum). Components use these; each backend converts
/// them to and from its vendor's generated type with converters generated from the same IDL. No
/// vendor header is needed here. docs/BUS.md, "Where each definition lives".
///
/// Mapping: `string<N>` → BoundedString<N>; bounded `sequence<T, N>` → std::vector<T> (checked
/// against N when written: WriteResult::kInvalid; the bound is `S::k<Member>Max`); `unsigned long`
/// → std::uint32_t; `long long` → std::int64_t; `unsigned long long` → std::uint64_t; `unsigned
/// short` → std::uint16_t; `octet` → std::uint8_t; IDL enums → enum classes with the same order;
/// `@default(v)` → the member's initial value.

#include <concepts>
#include <cstdint>
#include <string_view>

#include "wmr/bus/bounded_string.hpp"
#include "wmr/bus/messages_gen.hpp"
#include "wmr/bus/reflection.hpp"

namespace wmr::bus {

/// Bounds the rest of the code names, read from the generated types (the IDL states them).
inline constexpr std::size_t kRobotNameMax = decltype(WheelCommand::robot)::kMaxSize;
inline constexpr std::size_t kNameMax = decltype(Task::law)::kMaxSize;
inline constexpr std::size_t kStatusMessageMax = decltype(TaskStatus::message)::kMaxSize;
inline constexpr std::size_t kDriverNameMax = decltype(RobotStatus::driver)::kMaxSize;
inline constexpr std::size_t kDevicePathMax = decltype(RobotStatus::device)::kMaxSize;
inline constexpr std::size_t kLinkReasonMax = decltype(RobotStatus::link_reason)::kMaxSize;
inline constexpr std::size_t kTaskParamsMax = Task::kParamsMax;
inline constexpr std::size_t kTrajectoryParamsMax = TrajectorySpec::kParamsMax;
inline constexpr std::size_t kWaypointsMax = TrajectorySpec::kWaypointsMax;

using RobotName = BoundedString<kRobotNameMax>;  ///< `string<32>` robot names (the key)
using Name = BoundedString<kNameMax>;            ///< `string<32>` law, parameter, type names

/// RobotStatus::link_state (robot::LinkState, same values).
inline constexpr std::uint8_t kLinkUp = 0;
inline constexpr std::uint8_t kLinkDown = 1;

/// A topic type: one of AllMessages.
template <class T>
concept Message = requires {
  { T::kKind } -> std::convertible_to<MessageKind>;
  { T::kTypeName } -> std::convertible_to<std::string_view>;
};

}  // namespace wmr::bus

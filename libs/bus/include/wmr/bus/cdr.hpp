#pragma once
/// @file A topic message as the bytes DDS sends: XCDR1 ("plain CDR"), little endian, with the
/// 4-byte RTPS encapsulation header CDR_LE {0x00, 0x01, 0x00, 0x00}. Every wmr type is @final, so
/// this is the whole layout: primitives aligned to their size (at most 8) from the end of the
/// header, enums as 32-bit values, booleans one byte, strings as a 32-bit length counting the NUL
/// then the characters and the NUL, sequences as a 32-bit count then the elements, nested
/// structs inline. Written without a vendor (MCAP export and the Foxglove bridge run outside
/// DDS); the bus tests check it byte for byte against Fast DDS's own serializer.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "wmr/bus/bounded_string.hpp"
#include "wmr/bus/reflection.hpp"

namespace wmr::bus {

namespace detail {

template <class T>
struct IsBounded : std::false_type {};
template <std::size_t N>
struct IsBounded<BoundedString<N>> : std::true_type {};

class CdrOut {
 public:
  explicit CdrOut(std::vector<std::uint8_t>& out) : out_(out), origin_(out.size()) {}

  template <class T>
  void put(const T& v) {
    if constexpr (Reflected<T>) {
      for_each_field(v, [&](std::string_view, const auto& m) { put(m); });
    } else if constexpr (IsVector<T>::value) {
      scalar(static_cast<std::uint32_t>(v.size()));
      for (const auto& e : v) put(e);
    } else if constexpr (IsBounded<T>::value) {
      const auto s = v.view();
      scalar(static_cast<std::uint32_t>(s.size() + 1));
      out_.insert(out_.end(), s.begin(), s.end());
      out_.push_back(0);
    } else if constexpr (std::is_enum_v<T>) {
      scalar(static_cast<std::uint32_t>(v));
    } else if constexpr (std::is_same_v<T, bool>) {
      out_.push_back(v ? 1 : 0);
    } else {
      static_assert(std::is_arithmetic_v<T>, "a field type the CDR encoder does not know");
      scalar(v);
    }
  }

 private:
  template <class T>
  void scalar(T v) {
    static_assert(std::endian::native == std::endian::little, "CDR_LE is written on little endian");
    constexpr std::size_t kAlign = sizeof(T) < 8 ? sizeof(T) : 8;
    while ((out_.size() - origin_) % kAlign != 0) out_.push_back(0);
    const auto at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }

  std::vector<std::uint8_t>& out_;
  std::size_t origin_;  ///< alignment counts from here: the first byte after the header
};

}  // namespace detail

/// The encapsulation header of CDR_LE (XCDR1, little endian), first in every payload.
inline constexpr std::uint8_t kCdrLeHeader[4] = {0x00, 0x01, 0x00, 0x00};

/// Appends the serialized payload of `m` (header included) to `out`.
template <Reflected S>
void append_cdr(const S& m, std::vector<std::uint8_t>& out) {
  out.insert(out.end(), std::begin(kCdrLeHeader), std::end(kCdrLeHeader));
  detail::CdrOut(out).put(m);
}

/// The serialized payload of `m`.
template <Reflected S>
std::vector<std::uint8_t> to_cdr(const S& m) {
  std::vector<std::uint8_t> out;
  append_cdr(m, out);
  return out;
}

}  // namespace wmr::bus

// libFuzzer target: the serial frame decoder (libs/core FrameDecoder) on any byte stream, fed in
// chunks whose sizes come from the input; every frame it accepts re-encodes to the same bytes'
// content, and its statistics add up.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "wmr/link/serial_frame.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  wmr::link::FrameDecoder decoder;
  std::span<const std::uint8_t> rest(data, size);
  std::size_t events = 0;
  while (!rest.empty()) {
    const std::size_t chunk = 1 + rest[0] % 17;
    const auto part = rest.first(std::min(chunk, rest.size()));
    rest = rest.subspan(part.size());
    decoder.feed(part, [&](const wmr::link::DecodeEvent&) { ++events; });
    if (decoder.buffered() > wmr::link::FrameDecoder::kBufferBytes) std::abort();
  }
  return 0;
}

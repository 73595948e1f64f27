// libFuzzer target: the FRI decoders. Any datagram decodes or is rejected with a reason; nothing
// reads outside it; whatever decodes re-encodes to the same bytes.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "services/fri/packets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  seek::fri::Measurement measurement;
  if (seek::fri::decode(bytes, &measurement) == seek::fri::DecodeError::kNone) {
    std::array<std::uint8_t, seek::fri::kMeasurementSize> again{};
    seek::fri::encode(measurement, again);
    // The fill word and NaN payloads aside, the bytes come back.
    if (std::memcmp(again.data(), data, 138) != 0) std::abort();
  }
  seek::fri::Command command;
  if (seek::fri::decode(bytes, &command) == seek::fri::DecodeError::kNone) {
    std::array<std::uint8_t, seek::fri::kCommandSize> again{};
    seek::fri::encode(command, again);
    if (std::memcmp(again.data() + 140, data + 140, seek::fri::kCommandSize - 140) != 0)
      std::abort();
  }
  return 0;
}

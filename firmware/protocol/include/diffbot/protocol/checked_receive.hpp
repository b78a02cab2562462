#pragma once
/// Receiving one frame of an E2E-protected stream: decode, then the stream's E2E check, in the order the
/// checker needs (e2e.hpp). Used by every receiver of a protected stream, so they all judge frames alike.
/// O(1), allocation-free.

#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::protocol {

struct Receipt {
  DecodeStatus decode = DecodeStatus::kOk;  ///< kOk, or why the frame was rejected
  E2eStatus e2e = E2eStatus::kWrongCrc;     ///< the checker's verdict; kWrongCrc when it never got that far
  bool usable = false;                      ///< decoded and E2E-usable: the data may be used

  /// Intact and in range but not new (repeated, out of sequence): not used, not a broken frame.
  [[nodiscard]] bool stale() const { return decode == DecodeStatus::kOk && !usable; }
  /// An intact frame after lost frames or a sequence jump.
  [[nodiscard]] bool sequence_error() const {
    return decode == DecodeStatus::kOk && (e2e == E2eStatus::kOkSomeLost || e2e == E2eStatus::kWrongSequence);
  }
};

/// Decodes `f` into `out` and runs the stream's checker on it. `out` is written only when usable.
template <typename Message>
Receipt receive_checked(const hal::CanFrame& f, const NodeIds& ids, E2eReceiver& e2e, Message& out) {
  Receipt r;
  std::uint8_t counter = 0;
  Message m;
  r.decode = decode(f, ids, m, counter);
  if (!passed_crc(r.decode)) {
    // Only a CRC mismatch is a frame of this stream the checker must hear about; a wrong length, format or
    // identifier is not this stream's frame at all.
    if (r.decode == DecodeStatus::kWrongCrc) r.e2e = e2e.on_frame(counter, false);
    return r;
  }
  r.e2e = e2e.on_frame(counter, true);
  r.usable = r.decode == DecodeStatus::kOk && e2e_usable(r.e2e);
  if (r.usable) out = m;
  return r;
}

}  // namespace diffbot::protocol

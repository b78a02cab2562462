#pragma once
/// Exact length on the wire of a classic CAN data frame, 11-bit (base format) or 29-bit (extended format)
/// identifier, bit stuffing included, for bus-load figures. O(dlc), no allocation.

#include <cstdint>

#include "diffbot/hal/can.hpp"

namespace diffbot::hal {

/// CAN CRC-15 (polynomial 0x4599) over a bit sequence, as the controller computes it.
class CanCrc15 {
 public:
  void bit(bool b) {
    const bool top = ((crc_ >> 14) & 1u) != 0;
    crc_ = static_cast<std::uint16_t>((crc_ << 1) & 0x7FFFu);
    if (b != top) crc_ ^= 0x4599u;
  }
  [[nodiscard]] std::uint16_t value() const { return crc_; }

 private:
  std::uint16_t crc_ = 0;
};

/// Bits from start-of-frame to the end of the interframe space, with the stuff bits the frame really needs.
/// Base format: SOF, 11-bit id, RTR, IDE, r0, DLC, data, CRC. Extended format (kCanFlagExtended): SOF, the
/// identifier's top 11 bits, SRR and IDE (both recessive), its low 18 bits, RTR, r1, r0, DLC, data, CRC.
/// Stuffing covers SOF to the end of the CRC in both.
[[nodiscard]] inline unsigned can_frame_bits(const CanFrame& f) {
  bool bits[1 + 11 + 2 + 18 + 3 + 4 + 64 + 15];
  unsigned n = 0;
  const bool extended = (f.flags & kCanFlagExtended) != 0;
  bits[n++] = false;  // SOF
  if (extended) {
    const std::uint32_t id = f.id & kCanExtendedIdMask;
    for (int i = 28; i >= 18; --i) bits[n++] = ((id >> i) & 1u) != 0;
    bits[n++] = true;  // SRR
    bits[n++] = true;  // IDE: extended identifier
    for (int i = 17; i >= 0; --i) bits[n++] = ((id >> i) & 1u) != 0;
    bits[n++] = false;  // RTR: data frame
    bits[n++] = false;  // r1
  } else {
    for (int i = 10; i >= 0; --i) bits[n++] = ((f.id >> i) & 1u) != 0;
    bits[n++] = false;  // RTR: data frame
    bits[n++] = false;  // IDE: standard identifier
  }
  bits[n++] = false;  // r0
  const unsigned dlc = f.dlc > kCanMaxDlc ? kCanMaxDlc : f.dlc;
  for (int i = 3; i >= 0; --i) bits[n++] = ((dlc >> i) & 1u) != 0;
  for (unsigned b = 0; b < dlc; ++b)
    for (int i = 7; i >= 0; --i) bits[n++] = ((f.data[b] >> i) & 1u) != 0;
  CanCrc15 crc;
  for (unsigned i = 0; i < n; ++i) crc.bit(bits[i]);
  for (int i = 14; i >= 0; --i) bits[n++] = ((crc.value() >> i) & 1u) != 0;
  unsigned stuffed = 0, run = 0;
  bool last = true;
  for (unsigned i = 0; i < n; ++i) {
    if (i > 0 && bits[i] == last) {
      ++run;
    } else {
      run = 1;
      last = bits[i];
    }
    if (run == 5) {  // a complementary stuff bit follows, and starts a run of its own
      ++stuffed;
      last = !last;
      run = 1;
    }
  }
  return n + stuffed + 1 /*CRC delimiter*/ + 2 /*ACK*/ + 7 /*EOF*/ + 3 /*IFS*/;
}

/// The worst case of the same frame: one stuff bit per four bits of the stuffed region after the first.
[[nodiscard]] constexpr unsigned can_frame_bits_worst_case(unsigned dlc, bool extended = false) {
  const unsigned stuffed_region = (extended ? 54u : 34u) + 8u * dlc;
  return stuffed_region + (stuffed_region - 1u) / 4u + 13u;
}

}  // namespace diffbot::hal

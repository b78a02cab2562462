#include "diffbot/hal/can_bit_timing.hpp"

#include <gtest/gtest.h>

namespace diffbot::hal {
namespace {

TEST(CanBitTiming, FrameLengthLiesBetweenTheUnstuffedAndWorstCaseLengths) {
  for (unsigned dlc = 0; dlc <= 8; ++dlc) {
    CanFrame f;
    f.id = 0x123;
    f.dlc = static_cast<std::uint8_t>(dlc);
    for (unsigned i = 0; i < dlc; ++i) f.data[i] = static_cast<std::uint8_t>(0x5A + 37 * i);
    const unsigned bits = can_frame_bits(f);
    EXPECT_GE(bits, 47u + 8u * dlc) << dlc;
    EXPECT_LE(bits, can_frame_bits_worst_case(dlc)) << dlc;
  }
  EXPECT_EQ(can_frame_bits_worst_case(8), 135u);  // the textbook worst case of an 8-byte standard frame
}

TEST(CanBitTiming, AllZeroPayloadNeedsManyStuffBits) {
  CanFrame zeros;
  zeros.id = 0;
  zeros.dlc = 8;
  CanFrame mixed = zeros;
  mixed.data = {0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55};  // alternating bits: nothing to stuff there
  EXPECT_GT(can_frame_bits(zeros), can_frame_bits(mixed) + 10);
}

TEST(CanBitTiming, ExtendedFrameMatchesItsHandWrittenBitSequence) {
  // A VESC STATUS frame of controller 10 (packet 9): identifier 0x0000090A, ERPM 1000, 2.5 A, duty 0.1.
  // Stuffed region, written out (54 + 64 bits; [x] a stuff bit):
  //   SOF 0 | id28..18 00000000000 | SRR 1 IDE 1 | id17..0 001001000010100 ... | RTR 0 r1 0 r0 0 |
  //   DLC 1000 | 00 00 03 E8 00 19 00 64 | CRC 0x480B
  //   00000[1]00000[1]001100000[1]0100100001010000100000[1]00000[1]00000[1]00000[1]00000[1]1111[0]
  //   10100000[1]00000[1]00001100100000[1]00001100100100100000[1]001011
  // 118 bits + 13 stuff bits + CRC delimiter, ACK slot and delimiter, EOF, IFS (13) = 144.
  CanFrame f;
  f.id = 0x90A;
  f.flags = kCanFlagExtended;
  f.dlc = 8;
  f.data = {0x00, 0x00, 0x03, 0xE8, 0x00, 0x19, 0x00, 0x64};
  EXPECT_EQ(can_frame_bits(f), 144u);
  // The same identifier without payload: 54 bits, 4 stuff bits (the first 5 zeros, twice; two more runs).
  f.dlc = 0;
  EXPECT_EQ(can_frame_bits(f), 54u + 4u + 13u);
  // Twenty bits longer than the base-format frame before stuffing: SRR, IDE, 18 id bits (r1 replaces IDE).
  EXPECT_EQ(can_frame_bits_worst_case(8, true), 160u);  // the textbook worst case of an 8-byte extended frame
  for (unsigned dlc = 0; dlc <= 8; ++dlc) {
    CanFrame g;
    g.id = 0x1B0A;
    g.flags = kCanFlagExtended;
    g.dlc = static_cast<std::uint8_t>(dlc);
    for (unsigned i = 0; i < dlc; ++i) g.data[i] = static_cast<std::uint8_t>(0x5A + 37 * i);
    EXPECT_GE(can_frame_bits(g), 67u + 8u * dlc) << dlc;
    EXPECT_LE(can_frame_bits(g), can_frame_bits_worst_case(dlc, true)) << dlc;
  }
}

TEST(CanBitTiming, Crc15OfKnownSequence) {
  // The CRC register after shifting in a single 1 bit is the polynomial itself.
  CanCrc15 crc;
  crc.bit(true);
  EXPECT_EQ(crc.value(), 0x4599u);
}

}  // namespace
}  // namespace diffbot::hal

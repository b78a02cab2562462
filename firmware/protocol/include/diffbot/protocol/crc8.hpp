#pragma once
/// CRC-8 SAE J1850: polynomial 0x1D, initial value 0xFF, no reflection, final XOR 0xFF. The check value of
/// the ASCII bytes "123456789" is 0x4B. This is the CRC of AUTOSAR E2E profile 1 (Crc_CalculateCRC8).
///
/// Table-driven, MSB first: a 256-byte constexpr table (placed in flash on the MCU) and, per byte, one XOR
/// and one table load instead of the bitwise form's eight shift/XOR steps; the bitwise form is kept as the
/// reference the tests compare against (measured cost: docs/protocol.md, "Cost"). Every function is
/// constexpr, O(n) in the byte count, allocation-free, pure and reentrant.

#include <array>
#include <cstddef>
#include <cstdint>

namespace diffbot::protocol {

inline constexpr std::uint8_t kCrc8Polynomial = 0x1D;
inline constexpr std::uint8_t kCrc8Init = 0xFF;
inline constexpr std::uint8_t kCrc8XorOut = 0xFF;
inline constexpr std::uint8_t kCrc8CheckValue = 0x4B;  ///< CRC of "123456789"

/// One byte through the MSB-first shift register, eight steps. O(1).
[[nodiscard]] constexpr std::uint8_t crc8_shift_byte(std::uint8_t reg) {
  for (int bit = 0; bit < 8; ++bit) {
    const bool top = (reg & 0x80u) != 0;
    reg = static_cast<std::uint8_t>(reg << 1);
    if (top) reg = static_cast<std::uint8_t>(reg ^ kCrc8Polynomial);
  }
  return reg;
}

namespace detail {
[[nodiscard]] constexpr std::array<std::uint8_t, 256> make_crc8_table() {
  std::array<std::uint8_t, 256> table{};
  for (std::size_t i = 0; i < table.size(); ++i) table[i] = crc8_shift_byte(static_cast<std::uint8_t>(i));
  return table;
}
}  // namespace detail

/// table[i] = register i shifted through eight steps of the polynomial.
inline constexpr std::array<std::uint8_t, 256> kCrc8Table = detail::make_crc8_table();

/// Feeds one byte into a running register (no initial value or final XOR applied here). O(1).
[[nodiscard]] constexpr std::uint8_t crc8_update(std::uint8_t reg, std::uint8_t byte) {
  return kCrc8Table[static_cast<std::uint8_t>(reg ^ byte)];
}

/// CRC-8 SAE J1850 of `size` bytes (init 0xFF, final XOR 0xFF). `data` may be null when size is 0. O(size).
[[nodiscard]] constexpr std::uint8_t crc8_j1850(const std::uint8_t* data, std::size_t size) {
  std::uint8_t reg = kCrc8Init;
  for (std::size_t i = 0; i < size; ++i) reg = crc8_update(reg, data[i]);
  return static_cast<std::uint8_t>(reg ^ kCrc8XorOut);
}

/// The same CRC without the table (eight shift steps per byte). Reference for the tests. O(size).
[[nodiscard]] constexpr std::uint8_t crc8_j1850_bitwise(const std::uint8_t* data, std::size_t size) {
  std::uint8_t reg = kCrc8Init;
  for (std::size_t i = 0; i < size; ++i) reg = crc8_shift_byte(static_cast<std::uint8_t>(reg ^ data[i]));
  return static_cast<std::uint8_t>(reg ^ kCrc8XorOut);
}

static_assert([] {
  constexpr std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  return crc8_j1850(check, sizeof check) == kCrc8CheckValue;
}());

}  // namespace diffbot::protocol

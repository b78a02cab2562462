#pragma once
/// The `candump -L` log format (what canplayer replays and log2long reads), written and read in one place for
/// every log the project writes or takes in: "(1700000000.123456) vcan0 123#0011223344556677".
///
/// The identifier has exactly 3 hex digits for an 11-bit frame and exactly 8 for a 29-bit frame, chosen by
/// the frame's extended flag, never by its value: can-utils reads "90A#..." as the standard id 0x10A and
/// stops at "1B0A#..." ("incomplete CAN frame"). The reader refuses what can-utils refuses (any other width,
/// an 11-bit id above 7FF). Accepted frame forms: '#', 0..8 data bytes in hex, optionally "_<raw dlc>" for
/// dlc 9..15; "R" with an optional dlc digit for remote frames; "##<flags><data>" for CAN FD (kept, not
/// decoded); an 8-digit id with bit 29 set is an error frame. Host only: allocates.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "diffbot/hal/can.hpp"

namespace diffbot::hal {

struct CandumpRecord {
  std::string timestamp;     ///< as written, without the parentheses ("1700000000.123456")
  std::string interface;     ///< "vcan0"
  CanFrame frame{};          ///< the classic frame (id, dlc, flags, data); for FD only the id is set
  bool error_frame = false;  ///< identifier had CAN_ERR_FLAG set (the frame is an error report)
  bool fd = false;           ///< CAN FD frame ("##")
  std::vector<std::uint8_t> fd_data;
};

/// Parses one line; on a malformed line returns nullopt and describes the problem in `error` (the caller
/// names the line).
[[nodiscard]] std::optional<CandumpRecord> parse_candump_line(std::string_view line, std::string& error);

/// True for lines that carry nothing (empty or blanks only): they are skipped, not reported.
[[nodiscard]] bool blank_line(std::string_view line);

/// The cansend/candump form of a classic frame: "103#0011223344556677", "0000090A#00", "103#R".
[[nodiscard]] std::string format_frame(const CanFrame& f);

/// One log line without the newline: "(0000000001.000100) vbus0 0000090A#01020304", the time in
/// microseconds printed as candump prints it.
[[nodiscard]] std::string candump_line(std::uint64_t t_us, std::string_view iface, const CanFrame& f);

/// Upper-case hex of bytes, no separators.
[[nodiscard]] std::string hex_bytes(const std::uint8_t* data, std::size_t size);

}  // namespace diffbot::hal

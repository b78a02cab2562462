#pragma once
/// can-utils' log2long as a test oracle: a third-party reader of the candump -L logs the project writes.
/// log2long uses the parser canplayer replays with, so a log it reads line for line is one canplayer takes.

#include <cstdint>
#include <string>
#include <vector>

#include "diffbot/hal/can.hpp"

namespace diffbot::test_support {

/// One line as log2long printed it: "(1.000100)  vbus0  0000090A   [4]  01 02 03 04   '....'".
struct Log2LongFrame {
  std::string timestamp;  ///< without the parentheses
  std::string interface;
  hal::CanFrame frame{};  ///< id; extended when log2long printed 8 digits; remote for "remote request"
};

struct Log2LongRun {
  int status = -1;                    ///< log2long's exit status (1 and "incomplete CAN frame" on a bad line)
  std::vector<Log2LongFrame> frames;  ///< every line it printed, in order
  std::vector<std::string> unreadable;  ///< lines of its output this helper could not parse
  std::string error;                    ///< what log2long wrote to stderr
};

/// The log2long executable on PATH, or empty where can-utils is not installed.
[[nodiscard]] std::string find_log2long();

/// Runs log2long on the log text (through a temporary file) and parses what it prints.
[[nodiscard]] Log2LongRun run_log2long(const std::string& log_text);

}  // namespace diffbot::test_support

#pragma once
/// What the vision programs (diffbot-vision, diffbot-calibrate, and the simulation's diffbot-vision-sim and
/// diffbot-render-chessboards) share around their main: bad input as one line and exit status 2, other
/// failures as one line and 1, and the --board option's parse. Host only.

#include <stdexcept>
#include <string>

#include "diffbot/vision/stereo_calibration.hpp"

namespace diffbot::vision_node {

/// Bad usage or input: the program prints "<program>: <what>" and exits with status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A program's main: run(argc, argv), with UsageError reported as "<program>: <what>" and exit status 2, and
/// any other exception as "<program>: <what>" and 1.
int run_guarded(const char* program, int (*run)(int, char**), int argc, char** argv);

/// --board COLSxROWS with squares of `square` metres; UsageError naming the option otherwise.
[[nodiscard]] vision::ChessboardSpec board_option(const std::string& text, double square);

}  // namespace diffbot::vision_node

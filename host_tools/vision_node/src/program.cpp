#include "diffbot/vision_node/program.hpp"

#include <exception>
#include <iostream>

#include "diffbot/bench/node_cli.hpp"

namespace diffbot::vision_node {

int run_guarded(const char* program, int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << '\n';
    return tools::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << '\n';
    return tools::kExitFailure;
  }
}

vision::ChessboardSpec board_option(const std::string& text, double square) {
  const auto spec = vision::parse_chessboard_spec(text, square);
  if (!spec) throw UsageError("--board: expected COLSxROWS inner corners (e.g. 9x6), got '" + text + "'");
  return *spec;
}

}  // namespace diffbot::vision_node

#pragma once
/// --time-scale S of the simulation's bench processes (diffbot-drive-emu, diffbot-fw-sim,
/// diffbot-vision-sim): slow motion, every process's clock S x CLOCK_MONOTONIC (tools::ScaledTime;
/// docs/bench.md, "Lock-step and slow motion"). The shipped programs run at S = 1 and have no such option.

#include <CLI/CLI.hpp>

#include <string>

namespace diffbot::tools {

/// Adds --time-scale in [0.01, 1]; `condition` ("with --can: ") prefixes the help text.
inline CLI::Option* add_time_scale_option(CLI::App& app, double& scale, const std::string& condition = "") {
  return app
      .add_option("--time-scale", scale,
                  condition +
                      "slow motion, simulated time = S x CLOCK_MONOTONIC (0 < S <= 1; the same S on every "
                      "process of the bus)")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
}

}  // namespace diffbot::tools

#include "diffbot/bench/fw_node.hpp"

namespace diffbot::tools {

void add_fw_common_options(CLI::App& app, FwCommonOptions& o) {
  add_bus_options(app, o.bus, protocol::NodeRole::kController);
  app.add_option("--period-us", o.period_us, "control period [us]")
      ->check(CLI::Range(1000u, 1000000u))
      ->capture_default_str();
  app.add_option("--phase-us", o.phase_us,
                 "release at this offset after each multiple of the period on CLOCK_MONOTONIC; the driver "
                 "emulator sends its feedback at offset 0")
      ->capture_default_str();
  app.add_option("--reference-timeout-ms", o.reference_timeout_ms,
                 "no usable reference this long: active brake")
      ->check(CLI::Range(1.0, 60000.0))
      ->capture_default_str();
  app.add_option("--feedback-timeout-ms", o.feedback_timeout_ms,
                 "no usable wheel feedback this long: motors off")
      ->check(CLI::Range(1.0, 60000.0))
      ->capture_default_str();
  app.add_option(
         "--overrun-limit", o.overrun_limit,
         "releases a tick may miss in a row before the task is told of an overrun (task-overrun fault, "
         "motors off); 0 = every missed release, as on the board")
      ->capture_default_str();
}

bool fw_options_valid(const char* program, const FwCommonOptions& o) {
  if (o.phase_us >= o.period_us) {
    std::fprintf(stderr, "%s: --phase-us %u must be below --period-us %u\n", program, o.phase_us,
                 o.period_us);
    return false;
  }
  return true;
}

void apply_fw_common_options(const FwCommonOptions& o, FwConfigs& c) {
  c.task.ids = o.bus.ids;
  c.link.ids = o.bus.ids;
  c.task.period_us = o.period_us;
  c.task.reference_timeout_us = static_cast<std::uint32_t>(o.reference_timeout_ms * 1000.0);
  c.task.feedback_timeout_us = static_cast<std::uint32_t>(o.feedback_timeout_ms * 1000.0);
}

}  // namespace diffbot::tools

// The runs over the virtual CAN bus, in a unit of their own (the in-process runs are in run.cpp).
#include <memory>
#include <ostream>
#include <stdexcept>

#include "runner/run.hpp"
#include "runner/run_in.hpp"
#include "runner/virtual_bus_world.hpp"

namespace diffbot::sim {

RunResult run_virtual_bus(const Scenario& s, std::ostream* canlog, const TickSink& sink) {
  check_times(s);
  if (!(s.bus.reference_rate > 0.0)) throw std::invalid_argument("bus.reference_rate must be > 0");
  return dispatch_scalar(s, [&]<class C>(std::type_identity<C>, const typename C::Settings& cs) {
    constexpr bool bus = VirtualBusWorld::kVirtualBus;
    auto world = std::make_unique<VirtualBusWorld>(s, canlog, loop_schedule(s, bus).controller);
    if (!world->configure(task_config<float>(s, bus)))
      throw std::invalid_argument("the drives refused their configuration");
    return run_in<C>(s, *world, cs, sink);
  });
}

RunLog record_virtual_bus(const Scenario& s, std::ostream* canlog) {
  RunLog log;
  log.result = run_virtual_bus(s, canlog, [&](const TickRecord& r) { log.ticks.push_back(r); });
  return log;
}

}  // namespace diffbot::sim

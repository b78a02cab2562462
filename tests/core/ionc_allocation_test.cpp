// Proves the controller step never touches the heap: every allocation is counted while 10 000 steps run on
// a moving reference with the measured state wandering around it (the closed loop through the firmware
// task is counted in tests/app/control_task_allocation_test.cpp).

#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "diffbot/core/defaults.hpp"
#include "diffbot/core/ionc.hpp"
#include "diffbot/core/reference.hpp"

namespace diffbot::core {
namespace {

template <typename S>
IoncInput<S> input_at(int k, ReferenceGenerator<S>& ref) {
  const S t = S(k) * S(0.01);
  ref.update(Twist<S>{S(0.2), S(0.1) * std::sin(t)}, default_twist_limits<S>(), S(0.01));
  IoncInput<S> in;
  in.reference = ref.window();
  in.reference_twist = ref.twist();
  in.twist_ahead = ref.twist_ahead();
  in.has_twist_ahead = true;
  in.chi.pose = ref.window()[0] + Vec3<S>(S(1e-3) * std::sin(S(3) * t), S(1e-3) * std::cos(t), S(0));
  in.chi.wheel = wheel_speeds(ref.twist(), S(0.15), S(0.75)) * (S(1) + S(0.01) * std::sin(S(5) * t));
  in.chi.current = Vec2<S>(S(0.5) + S(0.1) * std::sin(t), S(0.5) - S(0.1) * std::cos(t));
  in.measured = k % 17 != 0;  // now and then a tick without a measurement
  ref.advance();
  return in;
}

template <typename S>
long allocations_during_steps(int steps) {
  Ionc<S> c;
  if (!c.configure(default_ionc_settings<S>())) return -1;
  ReferenceGenerator<S> ref;
  ref.reset(Vec3<S>::Zero());
  (void)c.step(input_at(0, ref));  // first step outside the window: nothing lazy hides
  test::start_counting_allocations();
  for (int k = 1; k <= steps; ++k) {
    const IoncOutput<S> out = c.step(input_at(k, ref));
    if (!out.valid) return -2;
  }
  return test::stop_counting_allocations();
}

TEST(IoncAllocation, CounterSeesAnAllocation) {
  test::start_counting_allocations();
  void* volatile p = ::operator new(24);  // volatile: the pair must not be optimised away
  const long n = test::stop_counting_allocations();
  ::operator delete(p);
  EXPECT_EQ(n, 1);
}

TEST(IoncAllocation, TenThousandDoubleStepsAllocateNothing) {
  EXPECT_EQ(allocations_during_steps<double>(10000), 0);
}

TEST(IoncAllocation, TenThousandFloatStepsAllocateNothing) {
  EXPECT_EQ(allocations_during_steps<float>(10000), 0);
}

}  // namespace
}  // namespace diffbot::core

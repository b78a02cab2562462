#include "libm_counters.hpp"

extern "C" {

volatile std::uint32_t diffbot_libm_calls[kLibmFunctions] = {};
volatile bool diffbot_libm_counting = false;

float __real_expf(float);
float __real_sinf(float);
float __real_cosf(float);
void __real_sincosf(float, float*, float*);
float __real_remainderf(float, float);
float __real_sqrtf(float);

static void count(unsigned f) {
  if (diffbot_libm_counting) diffbot_libm_calls[f] = diffbot_libm_calls[f] + 1u;
}

float __wrap_expf(float x) {
  count(0);
  return __real_expf(x);
}
float __wrap_sinf(float x) {
  count(1);
  return __real_sinf(x);
}
float __wrap_cosf(float x) {
  count(2);
  return __real_cosf(x);
}
void __wrap_sincosf(float x, float* s, float* c) {
  count(3);
  __real_sincosf(x, s, c);
}
float __wrap_remainderf(float x, float y) {
  count(4);
  return __real_remainderf(x, y);
}
float __wrap_sqrtf(float x) {
  count(5);
  return __real_sqrtf(x);
}

}  // extern "C"

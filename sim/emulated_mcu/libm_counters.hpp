#pragma once
/// Call counters of the --wrap'ed libm functions in the profiling image (libm_counters.cpp). Volatile and
/// in their own translation unit so the counts are those of the calls the compiled code really makes.

#include <cstdint>

inline constexpr unsigned kLibmFunctions = 6;  // expf, sinf, cosf, sincosf, remainderf, sqrtf

extern "C" {
extern volatile std::uint32_t diffbot_libm_calls[kLibmFunctions];
extern volatile bool diffbot_libm_counting;
}

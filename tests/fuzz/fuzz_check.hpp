#pragma once
// The fuzz targets' invariant check: a failed one aborts with the condition and line, which libFuzzer
// reports as a crash and saves the input for.
#include <cstdio>
#include <cstdlib>

#define DIFFBOT_CHECK(cond)                                                      \
  do {                                                                           \
    if (!(cond)) {                                                               \
      std::fprintf(stderr, "invariant failed: %s (line %d)\n", #cond, __LINE__); \
      std::abort();                                                              \
    }                                                                            \
  } while (0)

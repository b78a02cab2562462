#pragma once
/// Exit statuses of the emulated image, carried back as QEMU's exit status by SYS_EXIT_EXTENDED.

#include <cstdint>

namespace diffbot::board::emulated {

inline constexpr std::uint32_t kExitOk = 0;         ///< the run completed and its summary was printed
inline constexpr std::uint32_t kExitBadConfig = 2;  ///< LoopConfig{} was refused
inline constexpr std::uint32_t kExitFault = 3;      ///< a CPU fault (HardFault, BusFault, ...)
inline constexpr std::uint32_t kExitPanic = 4;      ///< assert, abort or pure virtual call
inline constexpr std::uint32_t kExitNoCounter = 6;  ///< SysTick did not count (benchmark only)

}  // namespace diffbot::board::emulated

#pragma once
/// STM32F446 peripheral registers used by the board support, written from RM0390 (STM32F446xx reference
/// manual, rev 6): base addresses (section 2.2.2), register maps and bit positions of the chapters named
/// below. Only what the board uses is spelled out; reserved gaps are padding. Header-only, no code.

#include <cstddef>
#include <cstdint>

#include "diffbot/board/mmio.hpp"

namespace diffbot::board::f446 {

// --- RCC, RM0390 section 6.3 -------------------------------------------------------------------------------
struct Rcc {
  Reg32 cr;        // 0x00
  Reg32 pllcfgr;   // 0x04
  Reg32 cfgr;      // 0x08
  Reg32 cir;       // 0x0C
  Reg32 ahb1rstr;  // 0x10
  Reg32 ahb2rstr;  // 0x14
  Reg32 ahb3rstr;  // 0x18
  Reg32 reserved0;
  Reg32 apb1rstr;  // 0x20
  Reg32 apb2rstr;  // 0x24
  Reg32 reserved1[2];
  Reg32 ahb1enr;  // 0x30
  Reg32 ahb2enr;  // 0x34
  Reg32 ahb3enr;  // 0x38
  Reg32 reserved2;
  Reg32 apb1enr;  // 0x40
  Reg32 apb2enr;  // 0x44
  Reg32 reserved3[11];
  Reg32 csr;  // 0x74
};
static_assert(offsetof(Rcc, apb1enr) == 0x40 && offsetof(Rcc, csr) == 0x74);

namespace rcc {
inline constexpr std::uint32_t kCrHsiOn = 1u << 0;
inline constexpr std::uint32_t kCrHsiReady = 1u << 1;
inline constexpr std::uint32_t kCrHseOn = 1u << 16;
inline constexpr std::uint32_t kCrHseReady = 1u << 17;
inline constexpr std::uint32_t kCrHseBypass = 1u << 18;
inline constexpr std::uint32_t kCrCssOn = 1u << 19;
inline constexpr std::uint32_t kCrPllOn = 1u << 24;
inline constexpr std::uint32_t kCrPllReady = 1u << 25;
inline constexpr unsigned kPllcfgrM = 0;   // PLLM[5:0]
inline constexpr unsigned kPllcfgrN = 6;   // PLLN[14:6]
inline constexpr unsigned kPllcfgrP = 16;  // PLLP[17:16]: 0 = /2, 1 = /4, 2 = /6, 3 = /8
inline constexpr std::uint32_t kPllcfgrSrcHse = 1u << 22;
inline constexpr unsigned kPllcfgrQ = 24;   // PLLQ[27:24]
inline constexpr unsigned kPllcfgrR = 28;   // PLLR[30:28]
inline constexpr unsigned kCfgrSw = 0;      // SW[1:0]: 2 = PLL_P
inline constexpr unsigned kCfgrSws = 2;     // SWS[3:2]
inline constexpr unsigned kCfgrHpre = 4;    // HPRE[7:4]: 0 = /1
inline constexpr unsigned kCfgrPpre1 = 10;  // PPRE1[12:10]: 5 = /4
inline constexpr unsigned kCfgrPpre2 = 13;  // PPRE2[15:13]: 4 = /2
inline constexpr std::uint32_t kAhb1GpioA = 1u << 0;
inline constexpr std::uint32_t kAhb1GpioB = 1u << 1;
inline constexpr std::uint32_t kApb1Tim2 = 1u << 0;
inline constexpr std::uint32_t kApb1Tim6 = 1u << 4;
inline constexpr std::uint32_t kApb1Can1 = 1u << 25;
inline constexpr std::uint32_t kApb1Pwr = 1u << 28;
inline constexpr std::uint32_t kCsrLsiOn = 1u << 0;
inline constexpr std::uint32_t kCsrRemoveFlags = 1u << 24;
inline constexpr std::uint32_t kCsrPinReset = 1u << 26;
inline constexpr std::uint32_t kCsrPowerOnReset = 1u << 27;
inline constexpr std::uint32_t kCsrSoftwareReset = 1u << 28;
inline constexpr std::uint32_t kCsrIwdgReset = 1u << 29;
}  // namespace rcc

// --- PWR, RM0390 section 5.4 -------------------------------------------------------------------------------
struct Pwr {
  Reg32 cr;   // 0x00
  Reg32 csr;  // 0x04
};
namespace pwr {
inline constexpr unsigned kCrVos = 14;  // VOS[15:14]: 3 = scale 1 (180 MHz with over-drive)
inline constexpr std::uint32_t kCrOverDrive = 1u << 16;
inline constexpr std::uint32_t kCrOverDriveSwitch = 1u << 17;
inline constexpr std::uint32_t kCsrOverDriveReady = 1u << 16;
inline constexpr std::uint32_t kCsrOverDriveSwitchReady = 1u << 17;
}  // namespace pwr

// --- FLASH interface, RM0390 section 3.8 -------------------------------------------------------------------
struct Flash {
  Reg32 acr;  // 0x00
};
namespace flash {
inline constexpr unsigned kAcrLatency = 0;  // LATENCY[3:0] wait states
inline constexpr std::uint32_t kAcrPrefetch = 1u << 8;
inline constexpr std::uint32_t kAcrICache = 1u << 9;
inline constexpr std::uint32_t kAcrDCache = 1u << 10;
}  // namespace flash

// --- GPIO, RM0390 section 7.4 ------------------------------------------------------------------------------
struct Gpio {
  Reg32 moder;    // 0x00: 2 bits per pin, 0 input, 1 output, 2 alternate function, 3 analog
  Reg32 otyper;   // 0x04
  Reg32 ospeedr;  // 0x08
  Reg32 pupdr;    // 0x0C: 0 none, 1 pull-up, 2 pull-down
  Reg32 idr;      // 0x10
  Reg32 odr;      // 0x14
  Reg32 bsrr;     // 0x18: low half sets, high half resets
  Reg32 lckr;     // 0x1C
  Reg32 afr[2];   // 0x20 AFRL (pins 0-7), 0x24 AFRH (pins 8-15), 4 bits per pin
};
static_assert(offsetof(Gpio, afr) == 0x20);

// --- TIM2 (general purpose, 32-bit) and TIM6 (basic), RM0390 sections 18.4 and 20.4 -----------------------
struct Timer {
  Reg32 cr1;    // 0x00
  Reg32 cr2;    // 0x04
  Reg32 smcr;   // 0x08
  Reg32 dier;   // 0x0C
  Reg32 sr;     // 0x10
  Reg32 egr;    // 0x14
  Reg32 ccmr1;  // 0x18
  Reg32 ccmr2;  // 0x1C
  Reg32 ccer;   // 0x20
  Reg32 cnt;    // 0x24
  Reg32 psc;    // 0x28
  Reg32 arr;    // 0x2C
  Reg32 rsv30;  // 0x30: reserved (no RCR on TIM2..TIM5 or TIM6)
  Reg32 ccr1;   // 0x34: capture/compare 1 (TIM2..TIM5 only; 32 bits on TIM2)
};
static_assert(offsetof(Timer, arr) == 0x2C);
static_assert(offsetof(Timer, ccr1) == 0x34);
namespace tim {
inline constexpr std::uint32_t kCr1Enable = 1u << 0;
inline constexpr std::uint32_t kCr1UpdateOnOverflowOnly = 1u << 2;  // URS: UG does not raise an interrupt
inline constexpr std::uint32_t kDierUpdate = 1u << 0;
inline constexpr std::uint32_t kDierCc1 = 1u << 1;  // CC1IE
inline constexpr std::uint32_t kSrUpdate = 1u << 0;
inline constexpr std::uint32_t kSrCc1 = 1u << 1;  // CC1IF, rc_w0
inline constexpr std::uint32_t kEgrUpdate = 1u << 0;
}  // namespace tim

// --- IWDG, RM0390 section 19.4 -----------------------------------------------------------------------------
struct Iwdg {
  Reg32 kr;   // 0x00
  Reg32 pr;   // 0x04: prescaler 0 = /4 .. 6 = /256
  Reg32 rlr;  // 0x08: 12-bit reload
  Reg32 sr;   // 0x0C
};
namespace iwdg {
inline constexpr std::uint32_t kKeyStart = 0xCCCCu;
inline constexpr std::uint32_t kKeyUnlock = 0x5555u;
inline constexpr std::uint32_t kKeyFeed = 0xAAAAu;
inline constexpr std::uint32_t kSrPrescalerBusy = 1u << 0;
inline constexpr std::uint32_t kSrReloadBusy = 1u << 1;
}  // namespace iwdg

// --- bxCAN, RM0390 section 30.9 ----------------------------------------------------------------------------
struct CanTxMailbox {
  Reg32 tir;   // identifier, TXRQ
  Reg32 tdtr;  // DLC
  Reg32 tdlr;  // data bytes 0-3
  Reg32 tdhr;  // data bytes 4-7
};
struct CanRxMailbox {
  Reg32 rir;
  Reg32 rdtr;
  Reg32 rdlr;
  Reg32 rdhr;
};
struct CanFilterBank {
  Reg32 fr1;
  Reg32 fr2;
};
struct Can {
  Reg32 mcr;   // 0x000
  Reg32 msr;   // 0x004
  Reg32 tsr;   // 0x008
  Reg32 rf0r;  // 0x00C
  Reg32 rf1r;  // 0x010
  Reg32 ier;   // 0x014
  Reg32 esr;   // 0x018
  Reg32 btr;   // 0x01C
  Reg32 reserved0[88];
  CanTxMailbox tx[3];  // 0x180
  CanRxMailbox rx[2];  // 0x1B0
  Reg32 reserved1[12];
  Reg32 fmr;   // 0x200
  Reg32 fm1r;  // 0x204
  Reg32 reserved2;
  Reg32 fs1r;  // 0x20C
  Reg32 reserved3;
  Reg32 ffa1r;  // 0x214
  Reg32 reserved4;
  Reg32 fa1r;  // 0x21C
  Reg32 reserved5[8];
  CanFilterBank bank[28];  // 0x240
};
static_assert(offsetof(Can, tx) == 0x180 && offsetof(Can, rx) == 0x1B0 && offsetof(Can, fmr) == 0x200);
static_assert(offsetof(Can, fa1r) == 0x21C && offsetof(Can, bank) == 0x240);

namespace can {
inline constexpr std::uint32_t kMcrInitRequest = 1u << 0;
inline constexpr std::uint32_t kMcrSleep = 1u << 1;
inline constexpr std::uint32_t kMcrTxFifoPriority = 1u << 2;
inline constexpr std::uint32_t kMcrNoAutoRetransmit = 1u << 4;
inline constexpr std::uint32_t kMcrAutoBusOff = 1u << 6;
inline constexpr std::uint32_t kMcrReset = 1u << 15;
inline constexpr std::uint32_t kMcrDebugFreeze = 1u << 16;
inline constexpr std::uint32_t kMsrInitAck = 1u << 0;
inline constexpr std::uint32_t kMsrSleepAck = 1u << 1;
inline constexpr std::uint32_t kMsrErrorInterrupt = 1u << 2;
inline constexpr std::uint32_t kTsrAbortRequest0 = 1u << 7;  // +8 per mailbox
inline constexpr unsigned kTsrEmpty0 = 26;                   // TME0..2 at 26..28
inline constexpr unsigned kRfrPending = 0;                   // FMP[1:0]
inline constexpr std::uint32_t kRfrFull = 1u << 3;
inline constexpr std::uint32_t kRfrOverrun = 1u << 4;
inline constexpr std::uint32_t kRfrRelease = 1u << 5;
inline constexpr std::uint32_t kIerTxEmpty = 1u << 0;
inline constexpr std::uint32_t kIerFifo0Pending = 1u << 1;
inline constexpr std::uint32_t kIerFifo0Overrun = 1u << 3;
inline constexpr std::uint32_t kIerErrorWarning = 1u << 8;
inline constexpr std::uint32_t kIerErrorPassive = 1u << 9;
inline constexpr std::uint32_t kIerBusOff = 1u << 10;
inline constexpr std::uint32_t kIerLastError = 1u << 11;
inline constexpr std::uint32_t kIerError = 1u << 15;
inline constexpr std::uint32_t kEsrWarning = 1u << 0;
inline constexpr std::uint32_t kEsrPassive = 1u << 1;
inline constexpr std::uint32_t kEsrBusOff = 1u << 2;
inline constexpr unsigned kEsrLastError = 4;  // LEC[6:4]; 7 is "set by software"
inline constexpr unsigned kEsrTec = 16;
inline constexpr unsigned kEsrRec = 24;
inline constexpr unsigned kBtrPrescaler = 0;   // BRP[9:0] = prescaler - 1
inline constexpr unsigned kBtrSegment1 = 16;   // TS1[19:16] = BS1 - 1
inline constexpr unsigned kBtrSegment2 = 20;   // TS2[22:20] = BS2 - 1
inline constexpr unsigned kBtrJumpWidth = 24;  // SJW[25:24] = SJW - 1
inline constexpr std::uint32_t kBtrLoopback = 1u << 30;
inline constexpr std::uint32_t kBtrSilent = 1u << 31;
inline constexpr std::uint32_t kIdRequest = 1u << 0;  // TXRQ in TIxR
inline constexpr std::uint32_t kIdRemote = 1u << 1;
inline constexpr std::uint32_t kIdExtended = 1u << 2;
inline constexpr unsigned kIdExtendedShift = 3;   // EXID[28:0] in bits 31:3
inline constexpr unsigned kIdStandardShift = 21;  // STID[10:0] in bits 31:21
inline constexpr std::uint32_t kFmrInit = 1u << 0;
inline constexpr unsigned kFmrCan2Start = 8;  // CAN2SB[13:8]
inline constexpr unsigned kCan1FilterBanks = 14;
}  // namespace can

// --- Debug MCU, RM0390 section 33.16 -----------------------------------------------------------------------
struct DbgMcu {
  Reg32 idcode;   // 0x00
  Reg32 cr;       // 0x04
  Reg32 apb1_fz;  // 0x08
  Reg32 apb2_fz;  // 0x0C
};
namespace dbgmcu {
inline constexpr std::uint32_t kApb1Tim2Stop = 1u << 0;
inline constexpr std::uint32_t kApb1Tim6Stop = 1u << 4;
inline constexpr std::uint32_t kApb1IwdgStop = 1u << 12;
inline constexpr std::uint32_t kApb1Can1Stop = 1u << 25;
}  // namespace dbgmcu

// --- Base addresses (RM0390 table 1) and interrupt numbers (RM0390 table 38) -------------------------------
inline constexpr std::uintptr_t kTim2Base = 0x40000000u;
inline constexpr std::uintptr_t kTim6Base = 0x40001000u;
inline constexpr std::uintptr_t kIwdgBase = 0x40003000u;
inline constexpr std::uintptr_t kCan1Base = 0x40006400u;
inline constexpr std::uintptr_t kPwrBase = 0x40007000u;
inline constexpr std::uintptr_t kGpioABase = 0x40020000u;
inline constexpr std::uintptr_t kGpioBBase = 0x40020400u;
inline constexpr std::uintptr_t kRccBase = 0x40023800u;
inline constexpr std::uintptr_t kFlashBase = 0x40023C00u;
inline constexpr std::uintptr_t kDbgMcuBase = 0xE0042000u;

inline constexpr unsigned kIrqCan1Tx = 19;
inline constexpr unsigned kIrqCan1Rx0 = 20;
inline constexpr unsigned kIrqCan1Rx1 = 21;
inline constexpr unsigned kIrqCan1Sce = 22;
inline constexpr unsigned kIrqTim2 = 28;
inline constexpr unsigned kIrqTim6Dac = 54;
inline constexpr unsigned kIrqCount = 97;  // positions 0..96

}  // namespace diffbot::board::f446

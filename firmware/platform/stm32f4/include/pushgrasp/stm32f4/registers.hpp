// Minimal STM32F405/F407 register map: addresses and bit positions from RM0090 (STM32F4
// reference manual) and PM0214 (Cortex-M4 programming manual), only what the drivers use.
// Registers are reached through reg(address); a peripheral is its base address plus the
// offsets below, so the same driver serves USART1/3/6 or TIM3/TIM4.
#pragma once

#include <cstdint>

namespace pushgrasp::stm32f4 {

using Address = std::uintptr_t;

/// The 32-bit memory-mapped register at `address` (a contract: a valid register address).
inline volatile std::uint32_t& reg(Address address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

/// Polls until (reg(address) & mask) == value, at most `loops` reads (peripherals that never
/// become ready — e.g. on QEMU, which models no RCC or CAN — must not hang the caller).
inline bool waitFor(Address address, std::uint32_t mask, std::uint32_t value, std::uint32_t loops) {
  for (std::uint32_t i = 0; i < loops; ++i) {
    if ((reg(address) & mask) == value) {
      return true;
    }
  }
  return false;
}

constexpr std::uint32_t bit(unsigned n) { return std::uint32_t{1} << n; }

// ---- Core peripherals (PM0214) ----------------------------------------------------------
namespace systick {
inline constexpr Address kCtrl = 0xE000E010, kLoad = 0xE000E014, kVal = 0xE000E018;
inline constexpr std::uint32_t kEnable = bit(0), kTickInt = bit(1), kClkSourceCpu = bit(2),
                               kCountFlag = bit(16);
}  // namespace systick

namespace nvic {
inline constexpr Address kIser = 0xE000E100, kIcer = 0xE000E180, kIcpr = 0xE000E280,
                         kIpr = 0xE000E400;
}

namespace scb {
inline constexpr Address kVtor = 0xE000ED08, kAircr = 0xE000ED0C, kShpr3 = 0xE000ED20,
                         kDemcr = 0xE000EDFC;
inline constexpr std::uint32_t kAircrVectKey = 0x05FAu << 16, kAircrSysResetReq = bit(2);
inline constexpr std::uint32_t kDemcrTrcEna = bit(24);
}  // namespace scb

namespace dwt {
inline constexpr Address kCtrl = 0xE0001000, kCycCnt = 0xE0001004;
inline constexpr std::uint32_t kCycCntEna = bit(0);
}

namespace dbgmcu {
inline constexpr Address kApb1Fz = 0xE0042008;
inline constexpr std::uint32_t kIwdgStop = bit(12);
}

// ---- Reset and clock control (RM0090 §7.3) ------------------------------------------------
namespace rcc {
inline constexpr Address kBase = 0x40023800;
inline constexpr Address kCr = kBase + 0x00, kPllCfgr = kBase + 0x04, kCfgr = kBase + 0x08,
                         kAhb1Enr = kBase + 0x30, kApb1Enr = kBase + 0x40,
                         kApb2Enr = kBase + 0x44, kCsr = kBase + 0x74;
// CR
inline constexpr std::uint32_t kHsiOn = bit(0), kHsiRdy = bit(1), kHseOn = bit(16),
                               kHseRdy = bit(17), kHseByp = bit(18), kPllOn = bit(24),
                               kPllRdy = bit(25);
// PLLCFGR: M [5:0], N [14:6], P [17:16] ((P/2)-1), SRC bit 22, Q [27:24]
inline constexpr unsigned kPllMShift = 0, kPllNShift = 6, kPllPShift = 16, kPllQShift = 24;
inline constexpr std::uint32_t kPllSrcHse = bit(22);
// CFGR: SW [1:0], SWS [3:2], HPRE [7:4], PPRE1 [12:10], PPRE2 [15:13]
inline constexpr std::uint32_t kSwMask = 0x3u, kSwPll = 0x2u, kSwsMask = 0xCu, kSwsPll = 0x8u;
inline constexpr std::uint32_t kPpre1Div4 = 0x5u << 10, kPpre2Div2 = 0x4u << 13;
// CSR
inline constexpr std::uint32_t kLsiOn = bit(0), kLsiRdy = bit(1), kRmvf = bit(24),
                               kIwdgRstf = bit(29);
// APB1ENR / APB2ENR bits
inline constexpr unsigned kApb1Tim2 = 0, kApb1Tim3 = 1, kApb1Tim4 = 2, kApb1Usart2 = 17,
                          kApb1Usart3 = 18, kApb1Can1 = 25, kApb1Pwr = 28;
inline constexpr unsigned kApb2Usart1 = 4, kApb2Usart6 = 5;
}  // namespace rcc

namespace flash {
inline constexpr Address kAcr = 0x40023C00;
inline constexpr std::uint32_t kPrftEn = bit(8), kIcEn = bit(9), kDcEn = bit(10),
                               kLatencyMask = 0x7u;
}

namespace pwr {
inline constexpr Address kCr = 0x40007000;
inline constexpr std::uint32_t kVos = bit(14);
}

// ---- GPIO (RM0090 §8.4) -------------------------------------------------------------------
namespace gpio {
inline constexpr Address kPortA = 0x40020000, kPortStride = 0x400;
inline constexpr Address port(unsigned index) { return kPortA + kPortStride * index; }
inline constexpr Address kModer = 0x00, kOtyper = 0x04, kOspeedr = 0x08, kPupdr = 0x0C,
                         kIdr = 0x10, kOdr = 0x14, kBsrr = 0x18, kAfrl = 0x20, kAfrh = 0x24;
inline constexpr unsigned kA = 0, kB = 1, kC = 2, kD = 3, kE = 4;
}  // namespace gpio

// ---- USART (RM0090 §30.6) -----------------------------------------------------------------
namespace usart {
inline constexpr Address kUsart1 = 0x40011000, kUsart2 = 0x40004400, kUsart3 = 0x40004800,
                         kUsart6 = 0x40011400;
inline constexpr Address kSr = 0x00, kDr = 0x04, kBrr = 0x08, kCr1 = 0x0C, kCr2 = 0x10,
                         kCr3 = 0x14;
// SR
inline constexpr std::uint32_t kPe = bit(0), kFe = bit(1), kNf = bit(2), kOre = bit(3),
                               kRxne = bit(5), kTc = bit(6), kTxe = bit(7);
// CR1
inline constexpr std::uint32_t kRe = bit(2), kTe = bit(3), kRxneIe = bit(5), kTxeIe = bit(7),
                               kUe = bit(13);
}  // namespace usart

// ---- General-purpose timers TIM2..TIM5 (RM0090 §18.4) ------------------------------------
namespace tim {
inline constexpr Address kTim2 = 0x40000000, kTim3 = 0x40000400, kTim4 = 0x40000800,
                         kTim5 = 0x40000C00;
inline constexpr Address kCr1 = 0x00, kDier = 0x0C, kSr = 0x10, kEgr = 0x14, kCnt = 0x24,
                         kPsc = 0x28, kArr = 0x2C;
inline constexpr std::uint32_t kCen = bit(0), kUrs = bit(2), kArpe = bit(7), kUie = bit(0),
                               kUif = bit(0), kUg = bit(0);
}  // namespace tim

// ---- Independent watchdog (RM0090 §19.4) --------------------------------------------------
namespace iwdg {
inline constexpr Address kKr = 0x40003000, kPr = 0x40003004, kRlr = 0x40003008,
                         kSr = 0x4000300C;
inline constexpr std::uint32_t kKeyUnlock = 0x5555, kKeyReload = 0xAAAA, kKeyStart = 0xCCCC;
}

// ---- bxCAN (RM0090 §32.9) -----------------------------------------------------------------
namespace can {
inline constexpr Address kCan1 = 0x40006400;
inline constexpr Address kMcr = 0x000, kMsr = 0x004, kTsr = 0x008, kRf0r = 0x00C,
                         kRf1r = 0x010, kIer = 0x014, kEsr = 0x018, kBtr = 0x01C;
inline constexpr Address txMailbox(unsigned i) { return 0x180 + 0x10 * i; }  // TIR,TDTR,TDLR,TDHR
inline constexpr Address rxFifo(unsigned i) { return 0x1B0 + 0x10 * i; }     // RIR,RDTR,RDLR,RDHR
inline constexpr Address kFmr = 0x200, kFm1r = 0x204, kFs1r = 0x20C, kFfa1r = 0x214,
                         kFa1r = 0x21C;
inline constexpr Address filterR1(unsigned bank) { return 0x240 + 8 * bank; }
inline constexpr Address filterR2(unsigned bank) { return 0x244 + 8 * bank; }
// MCR / MSR
inline constexpr std::uint32_t kInrq = bit(0), kSleep = bit(1), kTxfp = bit(2), kNart = bit(4),
                               kAwum = bit(5), kAbom = bit(6), kInak = bit(0), kSlak = bit(1);
// TSR: TME0..2 at bits 26..28
inline constexpr unsigned kTme0Shift = 26;
// RFxR
inline constexpr std::uint32_t kFmpMask = 0x3u, kFull = bit(3), kFovr = bit(4), kRfom = bit(5);
// IER
inline constexpr std::uint32_t kTmeIe = bit(0), kFmpIe0 = bit(1), kFovIe0 = bit(3),
                               kFmpIe1 = bit(4), kFovIe1 = bit(6), kBofIe = bit(10),
                               kErrIe = bit(15);
// ESR
inline constexpr std::uint32_t kBoff = bit(2);
// TIR / RIR
inline constexpr std::uint32_t kTxrq = bit(0), kRtr = bit(1), kIde = bit(2);
// FMR
inline constexpr std::uint32_t kFinit = bit(0);
}  // namespace can

/// Interrupt numbers (position in the vector table after the 16 system exceptions).
namespace irq {
inline constexpr unsigned kCan1Tx = 19, kCan1Rx0 = 20, kCan1Rx1 = 21, kCan1Sce = 22,
                          kTim2 = 28, kTim3 = 29, kTim4 = 30, kUsart1 = 37, kUsart2 = 38,
                          kUsart3 = 39, kUsart6 = 71;
inline constexpr unsigned kCount = 82;  // STM32F405/F407: IRQ 0..81
}  // namespace irq

}  // namespace pushgrasp::stm32f4

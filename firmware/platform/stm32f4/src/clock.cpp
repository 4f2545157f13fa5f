#include "pushgrasp/stm32f4/clock.hpp"

#include "pushgrasp/stm32f4/registers.hpp"

namespace pushgrasp::stm32f4 {

ClockTree configureClockTree168MHz(std::uint32_t hse_hz, bool hse_bypass,
                                   std::uint32_t max_wait_loops) {
  ClockTree tree{};
  // Voltage scale 1 is required above 144 MHz (RM0090 §5.1.4).
  reg(rcc::kApb1Enr) = reg(rcc::kApb1Enr) | bit(rcc::kApb1Pwr);
  reg(pwr::kCr) = reg(pwr::kCr) | pwr::kVos;

  std::uint32_t source_mhz = 16;  // HSI
  std::uint32_t pll_source = 0;
  reg(rcc::kCr) = reg(rcc::kCr) | (hse_bypass ? rcc::kHseByp : 0u);
  reg(rcc::kCr) = reg(rcc::kCr) | rcc::kHseOn;
  if (waitFor(rcc::kCr, rcc::kHseRdy, rcc::kHseRdy, max_wait_loops)) {
    source_mhz = hse_hz / 1000000u;
    pll_source = rcc::kPllSrcHse;
  } else {
    reg(rcc::kCr) = reg(rcc::kCr) & ~rcc::kHseOn;
    tree.hse_failed = true;
  }

  // VCO input 1 MHz (M = source MHz), VCO 336 MHz (N), SYSCLK = VCO / 2, USB = VCO / 7.
  const std::uint32_t m = source_mhz, n = 336, p_field = 0 /* P = 2 */, q = 7;
  reg(rcc::kPllCfgr) = (m << rcc::kPllMShift) | (n << rcc::kPllNShift) |
                       (p_field << rcc::kPllPShift) | pll_source | (q << rcc::kPllQShift);
  reg(rcc::kCr) = reg(rcc::kCr) | rcc::kPllOn;
  if (!waitFor(rcc::kCr, rcc::kPllRdy, rcc::kPllRdy, max_wait_loops)) {
    tree.pll_failed = true;
    return tree;
  }

  // 5 wait states at 168 MHz and 2.7–3.6 V (RM0090 table 10), with the caches on.
  reg(flash::kAcr) = flash::kPrftEn | flash::kIcEn | flash::kDcEn | 5u;
  if (!waitFor(flash::kAcr, flash::kLatencyMask, 5u, max_wait_loops)) {
    tree.pll_failed = true;
    return tree;
  }
  reg(rcc::kCfgr) = (reg(rcc::kCfgr) & ~0xFCF0u) | rcc::kPpre1Div4 | rcc::kPpre2Div2;  // HPRE=1
  reg(rcc::kCfgr) = (reg(rcc::kCfgr) & ~rcc::kSwMask) | rcc::kSwPll;
  if (!waitFor(rcc::kCfgr, rcc::kSwsMask, rcc::kSwsPll, max_wait_loops)) {
    tree.pll_failed = true;
    return tree;
  }
  tree.sysclk_hz = kClockTree168MHz.sysclk_hz;
  tree.pclk1_hz = kClockTree168MHz.pclk1_hz;
  tree.pclk2_hz = kClockTree168MHz.pclk2_hz;
  return tree;
}

}  // namespace pushgrasp::stm32f4

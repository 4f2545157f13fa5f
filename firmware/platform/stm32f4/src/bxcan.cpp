#include "pushgrasp/stm32f4/bxcan.hpp"

#include "pushgrasp/stm32f4/cortex.hpp"

namespace pushgrasp::stm32f4 {

namespace {

constexpr std::uint32_t kMaxStandardId = 0x7FF, kMaxExtendedId = 0x1FFFFFFF;

}  // namespace

CanStatus BxCan::start(Address base, std::uint32_t pclk1_hz, std::uint32_t bitrate,
                       unsigned priority, bool loopback, std::uint32_t max_wait_loops) {
  base_ = base;
  const CanBitTiming timing = canBitTiming(pclk1_hz, bitrate);
  if (!timing.valid) {
    return CanStatus::kBadBitTiming;
  }
  // Leave sleep, request initialisation (RM0090 §32.4.1).
  reg(base_ + can::kMcr) = (reg(base_ + can::kMcr) & ~can::kSleep) | can::kInrq;
  if (!waitFor(base_ + can::kMsr, can::kInak | can::kSlak, can::kInak, max_wait_loops)) {
    return CanStatus::kInitTimeout;
  }
  reg(base_ + can::kMcr) = can::kInrq | can::kAbom | can::kAwum | can::kTxfp;
  reg(base_ + can::kBtr) = timing.btr() | (loopback ? bit(30) : 0u);

  // Filters: CAN1 gets banks 0..13, all deactivated until setMaskFilter().
  reg(base_ + can::kFmr) = (14u << 8) | can::kFinit;
  reg(base_ + can::kFa1r) = 0;
  reg(base_ + can::kFmr) = 14u << 8;

  reg(base_ + can::kIer) = can::kFmpIe0 | can::kFovIe0 | can::kFmpIe1 | can::kFovIe1 |
                           can::kBofIe | can::kErrIe;
  reg(base_ + can::kMcr) = reg(base_ + can::kMcr) & ~can::kInrq;
  if (!waitFor(base_ + can::kMsr, can::kInak, 0, max_wait_loops)) {
    return CanStatus::kInitTimeout;  // no bus (11 recessive bits never seen)
  }
  enableIrq(irq::kCan1Rx0, priority);
  enableIrq(irq::kCan1Rx1, priority);
  enableIrq(irq::kCan1Sce, priority);
  return CanStatus::kOk;
}

std::uint32_t BxCan::encodeFilterId(std::uint32_t id, bool extended) const {
  // 32-bit filter layout (RM0090 fig. 342): STID[31:21] EXID[17:0] IDE RTR 0, i.e. the
  // same layout as the RIR register.
  return extended ? ((id << 3) | can::kIde) : (id << 21);
}

CanStatus BxCan::setMaskFilter(unsigned bank, std::uint32_t id, std::uint32_t mask, bool extended,
                               unsigned fifo) {
  if (bank >= kFilterBanks || fifo > 1 || id > (extended ? kMaxExtendedId : kMaxStandardId)) {
    return CanStatus::kInvalid;
  }
  const std::uint32_t b = bit(bank);
  reg(base_ + can::kFmr) = reg(base_ + can::kFmr) | can::kFinit;
  reg(base_ + can::kFa1r) = reg(base_ + can::kFa1r) & ~b;
  reg(base_ + can::kFm1r) = reg(base_ + can::kFm1r) & ~b;  // identifier/mask mode
  reg(base_ + can::kFs1r) = reg(base_ + can::kFs1r) | b;   // 32-bit scale
  reg(base_ + can::kFfa1r) = fifo == 0 ? (reg(base_ + can::kFfa1r) & ~b) : (reg(base_ + can::kFfa1r) | b);
  reg(base_ + can::filterR1(bank)) = encodeFilterId(id, extended);
  // The mask also compares IDE, so standard and extended frames never alias.
  reg(base_ + can::filterR2(bank)) = encodeFilterId(mask, extended) | can::kIde;
  reg(base_ + can::kFa1r) = reg(base_ + can::kFa1r) | b;
  reg(base_ + can::kFmr) = reg(base_ + can::kFmr) & ~can::kFinit;
  return CanStatus::kOk;
}

CanStatus BxCan::transmit(const CanFrame& frame) {
  if (frame.dlc > 8 || frame.id > (frame.extended ? kMaxExtendedId : kMaxStandardId)) {
    return CanStatus::kInvalid;
  }
  const std::uint32_t tsr = reg(base_ + can::kTsr);
  unsigned box = 3;
  for (unsigned i = 0; i < 3; ++i) {
    if ((tsr & bit(can::kTme0Shift + i)) != 0) {
      box = i;
      break;
    }
  }
  if (box == 3) {
    return CanStatus::kNoMailbox;
  }
  const Address mb = base_ + can::txMailbox(box);
  std::uint32_t low = 0, high = 0;
  for (unsigned i = 0; i < 4; ++i) {
    low |= std::uint32_t{frame.data[i]} << (8 * i);
    high |= std::uint32_t{frame.data[i + 4]} << (8 * i);
  }
  reg(mb + 0x4) = frame.dlc;
  reg(mb + 0x8) = low;
  reg(mb + 0xC) = high;
  reg(mb + 0x0) = encodeFilterId(frame.id, frame.extended) | (frame.remote ? can::kRtr : 0u) |
                  can::kTxrq;
  ++counters_.tx_frames;
  return CanStatus::kOk;
}

unsigned BxCan::freeMailboxes() const {
  const std::uint32_t tsr = reg(base_ + can::kTsr);
  unsigned n = 0;
  for (unsigned i = 0; i < 3; ++i) {
    n += (tsr & bit(can::kTme0Shift + i)) != 0 ? 1u : 0u;
  }
  return n;
}

bool BxCan::busOff() const { return (reg(base_ + can::kEsr) & can::kBoff) != 0; }

void BxCan::drainFifo(unsigned fifo) {
  const Address rfr = base_ + (fifo == 0 ? can::kRf0r : can::kRf1r);
  if ((reg(rfr) & can::kFovr) != 0) {
    ++counters_.rx_fifo_overruns;
    reg(rfr) = can::kFovr;  // write 1 to clear
  }
  while ((reg(rfr) & can::kFmpMask) != 0) {
    const Address box = base_ + can::rxFifo(fifo);
    const std::uint32_t rir = reg(box + 0x0);
    const std::uint32_t rdtr = reg(box + 0x4);
    const std::uint32_t low = reg(box + 0x8);
    const std::uint32_t high = reg(box + 0xC);
    reg(rfr) = can::kRfom;  // release the FIFO output mailbox
    const std::uint32_t head = head_;
    if (head - tail_ == kRxCapacity) {
      ++counters_.rx_ring_dropped;
      continue;
    }
    CanFrame& f = ring_[head % kRxCapacity];
    f.extended = (rir & can::kIde) != 0;
    f.remote = (rir & can::kRtr) != 0;
    f.id = f.extended ? (rir >> 3) : (rir >> 21);
    f.dlc = static_cast<std::uint8_t>((rdtr & 0xFu) > 8 ? 8 : (rdtr & 0xFu));
    f.filter_index = static_cast<std::uint8_t>((rdtr >> 8) & 0xFFu);
    for (unsigned i = 0; i < 4; ++i) {
      f.data[i] = static_cast<std::uint8_t>(low >> (8 * i));
      f.data[i + 4] = static_cast<std::uint8_t>(high >> (8 * i));
    }
    head_ = head + 1;
    ++counters_.rx_frames;
  }
}

bool BxCan::receive(CanFrame& frame) {
  const std::uint32_t tail = tail_;
  if (head_ == tail) {
    return false;
  }
  frame = ring_[tail % kRxCapacity];
  tail_ = tail + 1;
  return true;
}

void BxCan::onStatusInterrupt() {
  const std::uint32_t esr = reg(base_ + can::kEsr);
  counters_.tx_error_counter = static_cast<std::uint8_t>((esr >> 16) & 0xFFu);
  counters_.rx_error_counter = static_cast<std::uint8_t>((esr >> 24) & 0xFFu);
  if ((esr & can::kBoff) != 0) {
    ++counters_.bus_off_events;
  }
  // Clear the error interrupt (ERRI in MSR, write 1) and the last error code.
  reg(base_ + can::kMsr) = bit(2);
  reg(base_ + can::kEsr) = 0;
}

}  // namespace pushgrasp::stm32f4

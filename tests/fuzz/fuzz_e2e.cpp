// libFuzzer target for the E2E receiver, checked against a plain reference model of the rules in e2e.hpp.
//
// Input: byte 0 picks max_delta_counter (1..14); every further byte is one call: bit 7 set -> on_tick(); else
// bit 6 set -> reset(); else on_frame(counter = bits 0..3, crc_ok = !bit 4).
// Also checks the sender counter (AliveCounter) and the CRC table against the bitwise CRC on the same bytes.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "diffbot/protocol/crc8.hpp"
#include "diffbot/protocol/e2e.hpp"

namespace {

using namespace diffbot::protocol;

#include "fuzz_check.hpp"

/// The rules of e2e.hpp restated as simply as possible.
struct Model {
  int max_delta = 1;
  bool synced = false;
  int last = 0;
  bool frame_in_tick = false;
  bool usable_in_tick = false;
  E2eStatus last_status = E2eStatus::kNoNewData;
  E2eStatus last_usable = E2eStatus::kNoNewData;
  unsigned long long lost = 0;

  E2eStatus frame(int counter, bool crc_ok) {
    E2eStatus s;
    if (!crc_ok) {
      s = E2eStatus::kWrongCrc;
    } else if (!synced) {
      synced = true;
      last = counter;
      s = E2eStatus::kInitial;
    } else {
      int step = counter - last;
      if (step < 0) step += 16;
      if (step == 0) {
        s = E2eStatus::kRepeated;
      } else if (step == 1) {
        s = E2eStatus::kOk;
      } else if (step <= max_delta) {
        s = E2eStatus::kOkSomeLost;
        lost += static_cast<unsigned long long>(step - 1);
      } else {
        s = E2eStatus::kWrongSequence;
      }
      if (step != 0) last = counter;
    }
    frame_in_tick = true;
    last_status = s;
    if (s == E2eStatus::kOk || s == E2eStatus::kInitial || s == E2eStatus::kOkSomeLost) {
      usable_in_tick = true;
      last_usable = s;
    }
    return s;
  }

  E2eStatus tick() {
    const E2eStatus s = !frame_in_tick ? E2eStatus::kNoNewData : (usable_in_tick ? last_usable : last_status);
    frame_in_tick = false;
    usable_in_tick = false;
    return s;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  DIFFBOT_CHECK(crc8_j1850(data, size) == crc8_j1850_bitwise(data, size));

  E2eReceiver r;
  const auto max_delta = static_cast<std::uint8_t>(data[0] % 14 + 1);
  DIFFBOT_CHECK(r.configure(E2eConfig{max_delta}));
  DIFFBOT_CHECK(
      !r.configure(E2eConfig{static_cast<std::uint8_t>(data[0] % 2 == 0 ? 0 : 15 + data[0] % 100)}));
  Model m;
  m.max_delta = max_delta;
  AliveCounter sender;
  sender.reset(data[0]);
  unsigned long long frames = 0;
  unsigned long long no_data_ticks = 0;
  for (std::size_t i = 1; i < size; ++i) {
    const std::uint8_t op = data[i];
    const std::uint8_t expected_next = static_cast<std::uint8_t>((sender.peek() + 1) & 0x0F);
    DIFFBOT_CHECK(sender.next() < 16 && sender.peek() == expected_next);
    if (op & 0x80) {
      const E2eStatus s = r.on_tick();
      DIFFBOT_CHECK(s == m.tick());
      if (s == E2eStatus::kNoNewData) ++no_data_ticks;
    } else if (op & 0x40) {
      r.reset();
      m.synced = false;
      m.frame_in_tick = false;
      m.usable_in_tick = false;
      DIFFBOT_CHECK(!r.synchronised());
    } else {
      const E2eStatus s = r.on_frame(static_cast<std::uint8_t>(op & 0x0F), (op & 0x10) == 0);
      DIFFBOT_CHECK(s == m.frame(op & 0x0F, (op & 0x10) == 0));
      DIFFBOT_CHECK(s != E2eStatus::kNoNewData);
      ++frames;
    }
    DIFFBOT_CHECK(r.synchronised() == m.synced);
    if (m.synced) DIFFBOT_CHECK(r.last_counter() == m.last);
    DIFFBOT_CHECK(r.lost_frames() == m.lost);
  }
  DIFFBOT_CHECK(r.counters().total() == frames + no_data_ticks);
  DIFFBOT_CHECK(r.counters()[E2eStatus::kNoNewData] == no_data_ticks);
  return 0;
}

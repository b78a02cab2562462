// libFuzzer target for the candump -L line parser of the bench tools and the DBC-driven frame decoder.
// Invariants: a parsed classic frame is well-formed and formats back to a line that parses to the same frame;
// decoding it through diffbot.dbc never fails and reports a CRC verdict for every diffbot message.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "dbc.hpp"
#include "diffbot/hal/candump.hpp"
#include "frame_decoder.hpp"

#include "fuzz_check.hpp"

namespace {
const diffbot::tools::dbc::Database& database() {
  static const diffbot::tools::dbc::Database db = diffbot::tools::dbc::parse_file(DIFFBOT_PROTOCOL_DBC_PATH);
  return db;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace diffbot;
  static tools::FrameDecoder decoder(database());
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  std::string error;
  const auto r = hal::parse_candump_line(line, error);
  if (!r) {
    DIFFBOT_CHECK(!error.empty());
    return 0;
  }
  if (r->fd || r->error_frame) return 0;
  DIFFBOT_CHECK(r->frame.dlc <= 15);
  if (!(r->frame.flags & hal::kCanFlagRemote)) {
    const std::string again = "(" + r->timestamp + ") " + r->interface + " " + hal::format_frame(r->frame);
    std::string error2;
    const auto r2 = hal::parse_candump_line(again, error2);
    DIFFBOT_CHECK(r2.has_value());
    DIFFBOT_CHECK(r2->frame.id == r->frame.id && r2->frame.dlc == r->frame.dlc &&
                  r2->frame.flags == r->frame.flags);
    for (std::size_t i = 0; i < (r->frame.dlc > 8 ? 8u : r->frame.dlc); ++i)
      DIFFBOT_CHECK(r2->frame.data[i] == r->frame.data[i]);
  }
  const tools::DecodedFrame d = decoder.decode(r->frame);
  if (d.message != nullptr && d.dlc_ok && !(r->frame.flags & hal::kCanFlagRemote))
    DIFFBOT_CHECK(d.crc_ok.has_value());
  (void)tools::table_row(*r, d);
  (void)tools::dump_line(tools::to_json(1, *r, d));
  return 0;
}

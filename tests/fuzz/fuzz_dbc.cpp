// libFuzzer target for the DBC reader: arbitrary text either parses or throws DbcError (never anything else,
// never a crash), and every signal of a parsed database can be extracted from, and inserted into, a payload
// of its message's size.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "dbc.hpp"

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace dbc = diffbot::tools::dbc;
  dbc::Database db;
  try {
    db = dbc::parse(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const dbc::DbcError&) {
    return 0;
  }
  for (const dbc::Message& m : db.messages) {
    std::vector<std::uint8_t> payload(m.dlc, 0x5A);
    for (const dbc::Signal& s : m.signals) {
      DIFFBOT_CHECK(dbc::fits(s, payload.size()));
      const std::uint64_t bits = dbc::extract_bits(s, payload.data(), payload.size());
      dbc::insert_bits(s, bits, payload.data(), payload.size());
      DIFFBOT_CHECK(dbc::extract_bits(s, payload.data(), payload.size()) == bits);
      const double v = dbc::physical_value(s, bits);
      (void)dbc::in_range(s, v);
      (void)dbc::present(m, s, payload.data(), payload.size());
      if (s.value_type == dbc::ValueType::kInteger) {
        if (const auto enc = dbc::encode_physical(s, v)) (void)*enc;
      }
    }
  }
  return 0;
}

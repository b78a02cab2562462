#pragma once
/// Decodes classic CAN frames through a DBC alone (not through the firmware's decoders): every signal's
/// value, its range check, and for diffbot messages the E2E checks (CRC over the data ID, alive counter
/// sequence with the firmware's E2eReceiver per identifier). Also formats a decoded frame as a table row or a
/// JSON object. Host only.
///
/// E2E in the DBC: a message is protected when it has signals whose DiffbotE2eRole attribute is "Crc" and
/// "Counter"; its data ID is (ProtocolVersion << 11) | identifier (the DBC's DiffbotDataId attribute states
/// the same for the default node ids). The CRC signal must be a whole byte; the CRC covers the data ID, low
/// byte then high byte, and every other data byte in order.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dbc.hpp"
#include "diffbot/hal/candump.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::tools {

using hal::CandumpRecord;
using hal::hex_bytes;

struct DecodedSignal {
  const dbc::Signal* signal = nullptr;
  std::uint64_t bits = 0;
  double value = 0.0;  ///< physical
  bool in_range = true;
  bool e2e_field = false;  ///< the CRC or alive counter signal
};

struct DecodedFrame {
  const dbc::Message* message = nullptr;  ///< nullptr: identifier not in the DBC
  bool dlc_ok = true;                     ///< frame dlc equals the DBC's
  std::vector<DecodedSignal> signals;     ///< every present signal (empty when the dlc is wrong)
  std::optional<bool> crc_ok;             ///< set for E2E-protected messages
  std::optional<std::uint8_t> counter;
  std::optional<protocol::E2eStatus> e2e;
  [[nodiscard]] bool all_in_range() const;
};

class FrameDecoder {
 public:
  /// `node_ids`: when set, messages carrying DiffbotIdBase/DiffbotIdNode attributes are looked up under the
  /// identifiers these node ids give instead of the DBC's own. Throws std::invalid_argument on invalid ids.
  explicit FrameDecoder(const dbc::Database& db, std::optional<protocol::NodeIds> node_ids = std::nullopt);

  /// Decodes one frame; E2E state is kept per identifier across calls.
  DecodedFrame decode(const hal::CanFrame& f);

  [[nodiscard]] const dbc::Database& database() const { return db_; }

 private:
  const dbc::Database& db_;
  std::map<std::uint32_t, const dbc::Message*> standard_;  ///< identifier -> message
  std::map<std::uint32_t, const dbc::Message*> extended_;
  std::map<std::uint32_t, protocol::E2eReceiver> e2e_;
  unsigned protocol_version_ = protocol::kProtocolVersion;
};

/// Digits after the decimal point that show one step of the signal's factor.
[[nodiscard]] int decimals_for(const dbc::Signal& s);

/// "1700000000.123456  0x103  Reference            crc ok #3 initial  v_r=0.200 m/s omega_r=0.000 rad/s"
[[nodiscard]] std::string table_header();
[[nodiscard]] std::string table_row(const CandumpRecord& r, const DecodedFrame& d);

/// {"line", "time", "interface", "id", "extended", "dlc", "data", "message", "signals": {name: value},
///  "crc_ok", "counter", "e2e", "out_of_range": [names]}
[[nodiscard]] nlohmann::json to_json(std::size_t line, const CandumpRecord& r, const DecodedFrame& d);

/// One line of JSON; invalid UTF-8 (impossible from parse_candump_line, possible in a DBC) is replaced, not
/// thrown.
[[nodiscard]] std::string dump_line(const nlohmann::json& j);

}  // namespace diffbot::tools

#include "diffbot/hal/candump.hpp"

#include <cctype>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace diffbot::hal {

namespace {

constexpr std::uint32_t kCanErrFlag = 0x20000000u;

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool parse_hex_bytes(std::string_view s, std::vector<std::uint8_t>& out) {
  if (s.size() % 2 != 0) return false;
  for (std::size_t i = 0; i < s.size(); i += 2) {
    const int hi = hex_digit(s[i]);
    const int lo = hex_digit(s[i + 1]);
    if (hi < 0 || lo < 0) return false;
    out.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
  }
  return true;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

bool blank_line(std::string_view line) { return trim(line).empty(); }

namespace {

/// Fails with `error`: the parsers below return false after setting it.
bool fail(std::string& error, std::string what) {
  error = std::move(what);
  return false;
}

/// "(seconds.fraction)" at the start of the line; `rest` is what follows it.
bool parse_timestamp(std::string_view line, CandumpRecord& r, std::string_view& rest, std::string& error) {
  if (line.empty() || line.front() != '(') return fail(error, "expected '(' and a timestamp");
  const std::size_t close = line.find(')');
  if (close == std::string_view::npos) return fail(error, "timestamp without ')'");
  const std::string_view ts = line.substr(1, close - 1);
  const std::size_t dot = ts.find('.');
  bool ts_ok = !ts.empty() && dot != std::string_view::npos && dot > 0 && dot + 1 < ts.size();
  for (std::size_t i = 0; ts_ok && i < ts.size(); ++i) {
    ts_ok = i == dot || std::isdigit(static_cast<unsigned char>(ts[i]));
  }
  if (!ts_ok) return fail(error, "bad timestamp '" + std::string(ts) + "' (expected seconds.fraction)");
  r.timestamp = std::string(ts);
  rest = trim(line.substr(close + 1));
  return true;
}

/// "interface frame": the interface name, printable ASCII, and the one word of the frame after it.
bool parse_interface(std::string_view rest, CandumpRecord& r, std::string_view& frame, std::string& error) {
  const std::size_t space = rest.find_first_of(" \t");
  if (space == std::string_view::npos)
    return fail(error, "expected an interface name and a frame after the timestamp");
  r.interface = std::string(rest.substr(0, space));
  for (const char c : r.interface) {
    if (static_cast<unsigned char>(c) < 0x21 || static_cast<unsigned char>(c) > 0x7E)
      return fail(error, "interface name is not printable ASCII");
  }
  frame = trim(rest.substr(space));
  if (frame.find_first_of(" \t") != std::string_view::npos)
    return fail(error, "unexpected text after the frame");
  return true;
}

/// 3 hex digits (standard) or 8 (extended, or an error frame with CAN_ERR_FLAG).
bool parse_identifier(std::string_view id_text, CandumpRecord& r, std::string& error) {
  if (id_text.size() != 3 && id_text.size() != 8)
    return fail(
        error, "identifier '" + std::string(id_text) + "' must have 3 (standard) or 8 (extended) hex digits");
  std::uint32_t id = 0;
  for (const char c : id_text) {
    const int d = hex_digit(c);
    if (d < 0) return fail(error, "identifier '" + std::string(id_text) + "' is not hex");
    id = id * 16u + static_cast<std::uint32_t>(d);
  }
  if (id_text.size() == 3) {
    if (id > kCanStandardIdMask)
      return fail(error, "standard identifier " + std::string(id_text) + " above 7FF");
  } else {
    r.error_frame = (id & kCanErrFlag) != 0;
    if (!r.error_frame && id > kCanExtendedIdMask)
      return fail(error, "extended identifier " + std::string(id_text) + " above 1FFFFFFF");
    r.frame.flags = kCanFlagExtended;
  }
  r.frame.id = r.error_frame ? (id & kCanExtendedIdMask) : id;
  return true;
}

/// CAN FD, after "##": a flags digit and up to 64 data bytes.
bool parse_fd_payload(std::string_view payload, CandumpRecord& r, std::string& error) {
  if (payload.empty() || hex_digit(payload.front()) < 0)
    return fail(error, "CAN FD frame without a flags digit");
  payload.remove_prefix(1);
  if (!parse_hex_bytes(payload, r.fd_data) || r.fd_data.size() > 64)
    return fail(error, "bad CAN FD data '" + std::string(payload) + "'");
  r.fd = true;
  return true;
}

/// A remote frame, after "#R": an optional length digit 0..8.
bool parse_remote_payload(std::string_view length, CandumpRecord& r, std::string& error) {
  r.frame.flags = static_cast<std::uint8_t>(r.frame.flags | kCanFlagRemote);
  if (length.size() == 1 && std::isdigit(static_cast<unsigned char>(length.front())) &&
      length.front() <= '8') {
    r.frame.dlc = static_cast<std::uint8_t>(length.front() - '0');
  } else if (!length.empty()) {
    return fail(error, "bad remote frame length '" + std::string(length) + "'");
  }
  return true;
}

/// Classic data: up to 8 bytes, and with 8 an optional "_<raw dlc>" of 9..F.
bool parse_data_payload(std::string_view payload, CandumpRecord& r, std::string& error) {
  std::optional<int> raw_dlc;
  const std::size_t underscore = payload.find('_');
  if (underscore != std::string_view::npos) {
    const std::string_view d = payload.substr(underscore + 1);
    const int v = d.size() == 1 ? hex_digit(d.front()) : -1;
    if (v < 9) return fail(error, "bad dlc suffix '_" + std::string(d) + "' (9..F)");
    raw_dlc = v;
    payload = payload.substr(0, underscore);
  }
  std::vector<std::uint8_t> bytes;
  if (!parse_hex_bytes(payload, bytes))
    return fail(error, "data '" + std::string(payload) + "' is not an even number of hex digits");
  if (bytes.size() > kCanMaxDlc)
    return fail(error, "more than 8 data bytes (" + std::to_string(bytes.size()) + ")");
  if (raw_dlc && bytes.size() != kCanMaxDlc) return fail(error, "dlc suffix needs 8 data bytes");
  for (std::size_t i = 0; i < bytes.size(); ++i) r.frame.data[i] = bytes[i];
  r.frame.dlc = static_cast<std::uint8_t>(raw_dlc ? *raw_dlc : static_cast<int>(bytes.size()));
  return true;
}

}  // namespace

std::optional<CandumpRecord> parse_candump_line(std::string_view line, std::string& error) {
  CandumpRecord r;
  std::string_view rest, frame;
  if (!parse_timestamp(trim(line), r, rest, error) || !parse_interface(rest, r, frame, error))
    return std::nullopt;
  const std::size_t hash = frame.find('#');
  if (hash == std::string_view::npos) {
    error = "frame '" + std::string(frame) + "' has no '#'";
    return std::nullopt;
  }
  if (!parse_identifier(frame.substr(0, hash), r, error)) return std::nullopt;
  const std::string_view payload = frame.substr(hash + 1);
  bool ok = false;
  if (!payload.empty() && payload.front() == '#')
    ok = parse_fd_payload(payload.substr(1), r, error);
  else if (!payload.empty() && (payload.front() == 'R' || payload.front() == 'r'))
    ok = parse_remote_payload(payload.substr(1), r, error);
  else
    ok = parse_data_payload(payload, r, error);
  if (!ok) return std::nullopt;
  return r;
}

std::string hex_bytes(const std::uint8_t* data, std::size_t size) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string s;
  s.reserve(2 * size);
  for (std::size_t i = 0; i < size; ++i) {
    s.push_back(kDigits[data[i] >> 4]);
    s.push_back(kDigits[data[i] & 0x0F]);
  }
  return s;
}

std::string format_frame(const CanFrame& f) {
  char id[16];
  if (f.flags & kCanFlagExtended) {
    std::snprintf(id, sizeof id, "%08X", static_cast<unsigned>(f.id));
  } else {
    std::snprintf(id, sizeof id, "%03X", static_cast<unsigned>(f.id));
  }
  std::string s = std::string(id) + "#";
  if (f.flags & kCanFlagRemote) return s + "R";
  const std::size_t n = f.dlc > kCanMaxDlc ? kCanMaxDlc : f.dlc;
  s += hex_bytes(f.data.data(), n);
  if (f.dlc > kCanMaxDlc) {
    char suffix[8];
    std::snprintf(suffix, sizeof suffix, "_%X", static_cast<unsigned>(f.dlc));
    s += suffix;
  }
  return s;
}

std::string candump_line(std::uint64_t t_us, std::string_view iface, const CanFrame& f) {
  char ts[40];
  std::snprintf(ts, sizeof ts, "(%010llu.%06llu) ", static_cast<unsigned long long>(t_us / 1000000u),
                static_cast<unsigned long long>(t_us % 1000000u));
  std::string s(ts);
  s.append(iface);
  s.push_back(' ');
  s += format_frame(f);
  return s;
}

}  // namespace diffbot::hal

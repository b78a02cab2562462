#include "diffbot/protocol/vesc.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace diffbot::protocol::vesc {
namespace {

// Round to nearest: the VESC's own encoder truncates, which biases every command toward zero by up to a step.
EncodeStatus to_fixed(float v, float scale, std::int64_t lo, std::int64_t hi, std::int32_t& out) {
  if (!std::isfinite(v)) return EncodeStatus::kNotFinite;
  const double r = std::round(static_cast<double>(v) * static_cast<double>(scale));
  if (r < static_cast<double>(lo) || r > static_cast<double>(hi)) return EncodeStatus::kOutOfRange;
  out = static_cast<std::int32_t>(r);
  return EncodeStatus::kOk;
}

EncodeStatus to_i16(float v, float scale, std::int32_t& out) {
  return to_fixed(v, scale, std::numeric_limits<std::int16_t>::min(),
                  std::numeric_limits<std::int16_t>::max(), out);
}

void put_i32(std::uint8_t* p, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  p[0] = static_cast<std::uint8_t>(u >> 24);
  p[1] = static_cast<std::uint8_t>(u >> 16);
  p[2] = static_cast<std::uint8_t>(u >> 8);
  p[3] = static_cast<std::uint8_t>(u);
}

void put_i16(std::uint8_t* p, std::int32_t v) {
  const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
  p[0] = static_cast<std::uint8_t>(u >> 8);
  p[1] = static_cast<std::uint8_t>(u);
}

std::int32_t get_i32(const std::uint8_t* p) {
  const std::uint32_t u = (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
                          (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
  return static_cast<std::int32_t>(u);
}

std::int16_t get_i16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((std::uint16_t{p[0]} << 8) | p[1]));
}

// raw / scale rounded once to float: the nearest float (51000 mA gives 51.0f, where multiplying by the
// inexact 1e-3f gives 51.000004f), for every int32 raw value. Rounding once also makes
// decode(encode(decode(x))) equal decode(x) where the float is coarser than the raw step (SET_CURRENT above
// 16384 A).
float from_fixed(std::int32_t raw, float scale) {
  return static_cast<float>(static_cast<double>(raw) / static_cast<double>(scale));
}

hal::CanFrame frame(Packet p, std::uint8_t controller_id, std::uint8_t dlc) {
  hal::CanFrame f;
  f.id = frame_id(p, controller_id);
  f.flags = hal::kCanFlagExtended;
  f.dlc = dlc;
  return f;
}

/// Format, identifier and length. Commands addressed to the broadcast id are every VESC's.
DecodeStatus check(const hal::CanFrame& f, Packet p, std::uint8_t controller_id, std::uint8_t min_dlc,
                   bool command) {
  std::uint8_t packet = 0, id = 0;
  if ((f.flags & hal::kCanFlagExtended) == 0 || (f.flags & hal::kCanFlagRemote) != 0)
    return DecodeStatus::kWrongFormat;
  if (!parse_id(f, packet, id) || packet != static_cast<std::uint8_t>(p)) return DecodeStatus::kWrongId;
  if (id != controller_id && !(command && id == kBroadcastId)) return DecodeStatus::kWrongId;
  if (f.dlc < min_dlc || f.dlc > hal::kCanMaxDlc) return DecodeStatus::kWrongDlc;
  return DecodeStatus::kOk;
}

}  // namespace

EncodeStatus encode(const SetDuty& m, std::uint8_t controller_id, hal::CanFrame& out) {
  if (!std::isfinite(m.duty)) return EncodeStatus::kNotFinite;
  if (std::fabs(m.duty) > kMaxDuty) return EncodeStatus::kOutOfRange;
  std::int32_t raw = 0;
  if (const EncodeStatus s = to_fixed(m.duty, 1e5f, -100000, 100000, raw); s != EncodeStatus::kOk) return s;
  hal::CanFrame f = frame(Packet::kSetDuty, controller_id, 4);
  put_i32(f.data.data(), raw);
  out = f;
  return EncodeStatus::kOk;
}

EncodeStatus encode(const SetCurrent& m, std::uint8_t controller_id, hal::CanFrame& out) {
  std::int32_t raw = 0;
  if (!std::isfinite(m.current)) return EncodeStatus::kNotFinite;
  if (std::fabs(m.current) > kMaxCommandCurrent) return EncodeStatus::kOutOfRange;
  if (const EncodeStatus s = to_fixed(m.current, 1e3f, -2000000000, 2000000000, raw); s != EncodeStatus::kOk)
    return s;
  hal::CanFrame f = frame(Packet::kSetCurrent, controller_id, 4);
  put_i32(f.data.data(), raw);
  out = f;
  return EncodeStatus::kOk;
}

EncodeStatus encode(const Status& m, std::uint8_t controller_id, hal::CanFrame& out) {
  std::int32_t current = 0, duty = 0;
  if (const EncodeStatus s = to_i16(m.current, 10.0f, current); s != EncodeStatus::kOk) return s;
  // The decoder rejects a duty beyond +-1, so the encoder does not make one.
  if (const EncodeStatus s = to_fixed(m.duty, 1000.0f, -1000, 1000, duty); s != EncodeStatus::kOk) return s;
  hal::CanFrame f = frame(Packet::kStatus, controller_id, 8);
  put_i32(&f.data[0], m.erpm);
  put_i16(&f.data[4], current);
  put_i16(&f.data[6], duty);
  out = f;
  return EncodeStatus::kOk;
}

EncodeStatus encode(const Status4& m, std::uint8_t controller_id, hal::CanFrame& out) {
  std::int32_t v[4] = {};
  const float in[4] = {m.temp_fet, m.temp_motor, m.current_in, m.pid_pos};
  const float scale[4] = {10.0f, 10.0f, 10.0f, 50.0f};
  for (int i = 0; i < 4; ++i) {
    if (const EncodeStatus s = to_i16(in[i], scale[i], v[i]); s != EncodeStatus::kOk) return s;
  }
  hal::CanFrame f = frame(Packet::kStatus4, controller_id, 8);
  for (int i = 0; i < 4; ++i) put_i16(&f.data[static_cast<std::size_t>(2 * i)], v[i]);
  out = f;
  return EncodeStatus::kOk;
}

EncodeStatus encode(const Status5& m, std::uint8_t controller_id, hal::CanFrame& out) {
  std::int32_t v_in = 0;
  if (const EncodeStatus s = to_i16(m.input_voltage, 10.0f, v_in); s != EncodeStatus::kOk) return s;
  hal::CanFrame f = frame(Packet::kStatus5, controller_id, 8);
  put_i32(&f.data[0], m.tachometer);
  put_i16(&f.data[4], v_in);
  out = f;
  return EncodeStatus::kOk;
}

DecodeStatus decode(const hal::CanFrame& f, std::uint8_t controller_id, SetDuty& out) {
  if (const DecodeStatus s = check(f, Packet::kSetDuty, controller_id, 4, true); s != DecodeStatus::kOk)
    return s;
  const std::int32_t raw = get_i32(f.data.data());
  if (raw < -100000 || raw > 100000) return DecodeStatus::kOutOfRange;
  out.duty = from_fixed(raw, 1e5f);
  return DecodeStatus::kOk;
}

DecodeStatus decode(const hal::CanFrame& f, std::uint8_t controller_id, SetCurrent& out) {
  if (const DecodeStatus s = check(f, Packet::kSetCurrent, controller_id, 4, true); s != DecodeStatus::kOk)
    return s;
  // The 6-byte form carries an off delay after the current (ignored here, as the current is the same).
  out.current = from_fixed(get_i32(f.data.data()), 1e3f);
  return DecodeStatus::kOk;
}

DecodeStatus decode(const hal::CanFrame& f, std::uint8_t controller_id, Status& out) {
  if (const DecodeStatus s = check(f, Packet::kStatus, controller_id, 8, false); s != DecodeStatus::kOk)
    return s;
  Status m;
  m.erpm = get_i32(&f.data[0]);
  const std::int16_t duty = get_i16(&f.data[6]);
  if (duty < -1000 || duty > 1000) return DecodeStatus::kOutOfRange;
  m.current = from_fixed(get_i16(&f.data[4]), 10.0f);
  m.duty = from_fixed(duty, 1000.0f);
  out = m;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const hal::CanFrame& f, std::uint8_t controller_id, Status4& out) {
  if (const DecodeStatus s = check(f, Packet::kStatus4, controller_id, 8, false); s != DecodeStatus::kOk)
    return s;
  out.temp_fet = from_fixed(get_i16(&f.data[0]), 10.0f);
  out.temp_motor = from_fixed(get_i16(&f.data[2]), 10.0f);
  out.current_in = from_fixed(get_i16(&f.data[4]), 10.0f);
  out.pid_pos = from_fixed(get_i16(&f.data[6]), 50.0f);
  return DecodeStatus::kOk;
}

DecodeStatus decode(const hal::CanFrame& f, std::uint8_t controller_id, Status5& out) {
  if (const DecodeStatus s = check(f, Packet::kStatus5, controller_id, 6, false); s != DecodeStatus::kOk)
    return s;
  out.tachometer = get_i32(&f.data[0]);
  out.input_voltage = from_fixed(get_i16(&f.data[4]), 10.0f);
  return DecodeStatus::kOk;
}

}  // namespace diffbot::protocol::vesc

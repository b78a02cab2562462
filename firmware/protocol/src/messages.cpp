#include "diffbot/protocol/messages.hpp"

#include <bit>
#include <cmath>

#include "diffbot/protocol/crc8.hpp"
#include "diffbot/protocol/fixed_point.hpp"

namespace diffbot::protocol {

namespace {

using Data = std::array<std::uint8_t, hal::kCanMaxDlc>;

// Bits 0..7 CRC, 8..11 alive counter: present in every frame.
constexpr std::uint64_t kHeaderMask = 0xFFFu;
constexpr std::uint8_t kCounterShift = 8;
constexpr std::uint8_t kMaxCounter = 15;

[[nodiscard]] constexpr std::uint32_t low_mask(std::uint8_t length) {
  return length >= 32 ? 0xFFFFFFFFu : (1u << length) - 1u;
}

[[nodiscard]] constexpr std::uint64_t bits_mask(std::uint8_t start, std::uint8_t length) {
  return static_cast<std::uint64_t>(low_mask(length)) << start;
}

/// The 8 data bytes as one little-endian word (a plain copy on little-endian targets).
[[nodiscard]] std::uint64_t load(const Data& d) {
  if constexpr (std::endian::native == std::endian::little) {
    return std::bit_cast<std::uint64_t>(d);
  } else {
    std::uint64_t w = 0;
    for (std::size_t i = 0; i < d.size(); ++i) w |= static_cast<std::uint64_t>(d[i]) << (8u * i);
    return w;
  }
}

void store(std::uint64_t w, Data& d) {
  if constexpr (std::endian::native == std::endian::little) {
    d = std::bit_cast<Data>(w);
  } else {
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = static_cast<std::uint8_t>(w >> (8u * i));
  }
}

/// A fixed-point physical signal: raw = round(physical * inv_scale); signed: raw in [-raw_max, raw_max],
/// unsigned: raw in [0, raw_max].
struct Scaled {
  std::uint8_t start;
  std::uint8_t length;
  bool is_signed;
  std::int32_t inv_scale;  // an integer, so that the layout can be a template argument (no float NTTP needed)
  std::int32_t raw_max;

  [[nodiscard]] constexpr float scale_inverse() const { return static_cast<float>(inv_scale); }
  [[nodiscard]] constexpr float max() const { return static_cast<float>(raw_max) / scale_inverse(); }
  [[nodiscard]] constexpr float min() const { return is_signed ? -max() : 0.0f; }
  [[nodiscard]] constexpr std::uint64_t mask() const { return bits_mask(start, length); }
  /// The "no valid value" code.
  [[nodiscard]] constexpr std::uint32_t invalid_code() const {
    return is_signed ? (1u << (length - 1u)) : low_mask(length);
  }
};

/// A plain bit field (flags, enumerators, integer counters).
struct Bits {
  std::uint8_t start;
  std::uint8_t length;
  [[nodiscard]] constexpr std::uint64_t mask() const { return bits_mask(start, length); }
};

/// Two scaled fields sharing a range selector (messages.hpp, "Range selectors"): `a` and `b` are range 0's
/// layouts; range k divides their inv_scale by 10^k and keeps raw_max, so it spans 10^k times as much.
struct RangedPair {
  Scaled a;
  Scaled b;
  Bits selector;

  [[nodiscard]] static constexpr Scaled at(Scaled f, std::uint8_t k) {
    return Scaled{f.start, f.length, f.is_signed, f.inv_scale / range_factor(k), f.raw_max};
  }
  /// Every range's inv_scale is an integer and the selector holds every range.
  [[nodiscard]] constexpr bool valid() const {
    const std::int32_t top = range_factor(kMaxRange);
    return a.inv_scale % top == 0 && b.inv_scale % top == 0 && a.raw_max % 10 == 0 && b.raw_max % 10 == 0 &&
           a.is_signed && b.is_signed && low_mask(selector.length) == kMaxRange;
  }
};

// ---- Layouts (diffbot.dbc describes the same; the agreement test checks it)

namespace command {
constexpr Bits kCode{16, 8};
constexpr std::uint64_t kUsed = kHeaderMask | kCode.mask();
}  // namespace command

namespace motor_command {
constexpr Bits kEnable{12, 1};
constexpr Bits kRange{13, 2};  // bit 15 stays reserved
constexpr Scaled kU1{16, 16, true, 1000, 32000};
constexpr Scaled kU2{32, 16, true, 1000, 32000};
constexpr RangedPair kU{kU1, kU2, kRange};
constexpr std::uint64_t kUsed = kHeaderMask | kEnable.mask() | kRange.mask() | kU1.mask() | kU2.mask();
static_assert(kU.valid() && kU1.max() == kMaxVoltage);
static_assert(RangedPair::at(kU1, kMaxRange).max() == kMaxVoltageAnyRange);
}  // namespace motor_command

namespace motor_feedback {
constexpr Bits kEnabled{12, 1};
constexpr Bits kFault{13, 1};
constexpr Bits kRange{14, 2};
constexpr Scaled kWheelSpeed{16, 16, true, 1000, 30000};
constexpr Scaled kCurrent{32, 16, true, 2000, 30000};
constexpr RangedPair kSpeedCurrent{kWheelSpeed, kCurrent, kRange};
constexpr Bits kEncoderCount{48, 16};  // a raw position: not range-scaled
constexpr std::uint64_t kUsed = kHeaderMask | kEnabled.mask() | kFault.mask() | kRange.mask() |
                                kWheelSpeed.mask() | kCurrent.mask() | kEncoderCount.mask();
static_assert(kSpeedCurrent.valid() && kWheelSpeed.max() == kMaxWheelSpeed && kCurrent.max() == kMaxCurrent);
static_assert(RangedPair::at(kWheelSpeed, kMaxRange).max() == kMaxWheelSpeedAnyRange &&
              RangedPair::at(kCurrent, kMaxRange).max() == kMaxCurrentAnyRange);
}  // namespace motor_feedback

namespace reference {
constexpr Scaled kV{16, 16, true, 1000, 5000};
constexpr Scaled kOmega{32, 16, true, 1000, 10000};
constexpr std::uint64_t kUsed = kHeaderMask | kV.mask() | kOmega.mask();
static_assert(kV.max() == kMaxLinearVelocity && kOmega.max() == kMaxAngularVelocity);
}  // namespace reference

namespace pose {  // ReferencePose, TelemetryPose and SimTruthPose
constexpr Scaled kX{16, 16, true, 1000, 32767};
constexpr Scaled kY{32, 16, true, 1000, 32767};
constexpr Scaled kTheta{48, 16, true, 10000, 31416};
constexpr std::uint64_t kUsed = kHeaderMask | kX.mask() | kY.mask() | kTheta.mask();
static_assert(kX.max() == kMaxPosition && kTheta.max() == kMaxHeading);
}  // namespace pose

namespace heartbeat {
constexpr Bits kState{12, 4};
constexpr Bits kFaults{16, 20};
constexpr Bits kInvalidFrames{36, 12};
constexpr Bits kOverruns{48, 8};
constexpr Bits kBusOffCount{56, 8};
constexpr std::uint64_t kUsed = kHeaderMask | kState.mask() | kFaults.mask() | kInvalidFrames.mask() |
                                kOverruns.mask() | kBusOffCount.mask();
}  // namespace heartbeat

namespace tracking {
constexpr Scaled kEx{16, 16, true, 10000, 32767};
constexpr Scaled kEy{32, 16, true, 10000, 32767};
constexpr Scaled kEtheta{48, 16, true, 10000, 32767};
constexpr std::uint64_t kUsed = kHeaderMask | kEx.mask() | kEy.mask() | kEtheta.mask();
static_assert(kEx.max() == kMaxTrackingPosition && kEtheta.max() == kMaxTrackingHeading);
}  // namespace tracking

namespace ident_pose {
constexpr Scaled kEx{16, 16, true, 100000, 32767};
constexpr Scaled kEy{32, 16, true, 100000, 32767};
constexpr Scaled kEtheta{48, 16, true, 100000, 32767};
constexpr std::uint64_t kUsed = kHeaderMask | kEx.mask() | kEy.mask() | kEtheta.mask();
static_assert(kEx.max() == kMaxIdentPosition && kEtheta.max() == kMaxIdentHeading);
}  // namespace ident_pose

namespace ident_drive {
constexpr Scaled kEnu1{16, 12, true, 1000, 2047};
constexpr Scaled kEnu2{28, 12, true, 1000, 2047};
constexpr Scaled kEi1{40, 12, true, 1000, 2047};
constexpr Scaled kEi2{52, 12, true, 1000, 2047};
constexpr std::uint64_t kUsed = kHeaderMask | kEnu1.mask() | kEnu2.mask() | kEi1.mask() | kEi2.mask();
static_assert(kEnu1.max() == kMaxIdentWheelSpeed && kEi1.max() == kMaxIdentCurrent);
}  // namespace ident_drive

namespace clf {
constexpr Bits kValid{12, 1};
constexpr Bits kU1Saturated{13, 1};
constexpr Bits kU2Saturated{14, 1};
constexpr Scaled kMargin{16, 24, true, 1000000, 4000000};
constexpr Scaled kLyapunov{40, 24, false, 100000, 4000000};
constexpr std::uint64_t kUsed = kHeaderMask | kValid.mask() | kU1Saturated.mask() | kU2Saturated.mask() |
                                kMargin.mask() | kLyapunov.mask();
static_assert(kMargin.max() == kMaxClfMargin && kLyapunov.max() == kMaxLyapunov);
}  // namespace clf

namespace cycle {
constexpr Scaled kAgeMin{16, 12, false, 100, 4094};
constexpr Scaled kAgeMedian{28, 12, false, 100, 4094};
constexpr Scaled kAgeMax{40, 12, false, 100, 4094};
constexpr Bits kLate{52, 12};
constexpr std::uint64_t kUsed =
    kHeaderMask | kAgeMin.mask() | kAgeMedian.mask() | kAgeMax.mask() | kLate.mask();
static_assert(kAgeMax.max() == kMaxCycleAge);
}  // namespace cycle

namespace sync_frame {
constexpr std::uint64_t kUsed = kHeaderMask;  // no payload: every bit after the counter is reserved
}  // namespace sync_frame

// ---- Packing

/// A finite value inside the field's span (the encoder's range check).
[[nodiscard]] constexpr bool fits(const Scaled& f, float v) { return v >= f.min() && v <= f.max(); }

/// A code of range k > 0 that range k - 1 also holds (10 |raw| <= raw_max).
[[nodiscard]] constexpr bool within_lower_range(const Scaled& f, std::int32_t raw) {
  return (raw < 0 ? -raw : raw) <= f.raw_max / 10;
}

/// Accumulates a payload; the first refused value fixes the status and later puts are ignored. The layouts
/// are template arguments, so every shift, mask and limit is a constant in the generated code.
class Writer {
 public:
  template <Scaled F>
  void put(float v) {
    if (status_ != EncodeStatus::kOk) return;
    if (!std::isfinite(v)) {
      status_ = EncodeStatus::kNotFinite;
      return;
    }
    if (!(v >= F.min() && v <= F.max())) {
      status_ = EncodeStatus::kOutOfRange;
      return;
    }
    const std::int32_t raw = round_to_int32(v * F.scale_inverse());  // |v * inv_scale| <= raw_max < 2^23
    if (raw > F.raw_max || raw < (F.is_signed ? -F.raw_max : 0)) {   // cannot happen after the range check
      status_ = EncodeStatus::kOutOfRange;
      return;
    }
    put_bits<Bits{F.start, F.length}>(static_cast<std::uint32_t>(raw));  // two's complement, masked to length
  }

  /// Two fields sharing a range selector: each value is checked in turn like put() (NaN/Inf kNotFinite,
  /// beyond range 3 kOutOfRange), then both are written at the smallest range whose span holds both, and
  /// the selector with them. When both codes land within range k - 1's codes (a value just above range
  /// k - 1's edge rounding onto it), the frame is sent at range k - 1: frames are canonical.
  template <RangedPair P>
  void put_ranged(float a, float b) {
    check(RangedPair::at(P.a, kMaxRange), a);
    check(RangedPair::at(P.b, kMaxRange), b);
    if (status_ != EncodeStatus::kOk) return;
    std::uint8_t k = 0;
    while (k < kMaxRange && !(fits(RangedPair::at(P.a, k), a) && fits(RangedPair::at(P.b, k), b))) ++k;
    std::int32_t raw_a = round_to_int32(a * RangedPair::at(P.a, k).scale_inverse());  // |raw| <= raw_max
    std::int32_t raw_b = round_to_int32(b * RangedPair::at(P.b, k).scale_inverse());
    if (k > 0 && within_lower_range(P.a, raw_a) && within_lower_range(P.b, raw_b)) {
      --k;
      raw_a *= 10;
      raw_b *= 10;
    }
    put_bits<Bits{P.a.start, P.a.length}>(static_cast<std::uint32_t>(raw_a));
    put_bits<Bits{P.b.start, P.b.length}>(static_cast<std::uint32_t>(raw_b));
    put_bits<P.selector>(std::uint32_t{k});
  }

  template <Bits F>
  void put_bits(std::uint32_t value) {
    word_ |= static_cast<std::uint64_t>(value & low_mask(F.length)) << F.start;
  }

  /// put()'s value checks alone: the first refusal fixes the status.
  void check(const Scaled& f, float v) {
    if (status_ != EncodeStatus::kOk) return;
    if (!std::isfinite(v)) {
      status_ = EncodeStatus::kNotFinite;
    } else if (!fits(f, v)) {
      status_ = EncodeStatus::kOutOfRange;
    }
  }

  template <Bits F>
  void put_flag(bool value) {
    put_bits<F>(value ? std::uint32_t{1} : std::uint32_t{0});
  }

  void refuse(EncodeStatus s) {
    if (status_ == EncodeStatus::kOk) status_ = s;
  }

  [[nodiscard]] EncodeStatus status() const { return status_; }
  [[nodiscard]] std::uint64_t word() const { return word_; }

 private:
  std::uint64_t word_ = 0;
  EncodeStatus status_ = EncodeStatus::kOk;
};

/// Reads a payload; the first rejected value fixes the status and later gets return 0.
class Reader {
 public:
  explicit Reader(std::uint64_t word) : word_(word) {}

  template <Bits F>
  [[nodiscard]] std::uint32_t get_bits() const {
    return static_cast<std::uint32_t>(word_ >> F.start) & low_mask(F.length);
  }

  template <Bits F>
  [[nodiscard]] bool flag() const {
    return get_bits<F>() != 0u;
  }

  template <Scaled F>
  [[nodiscard]] float get() {
    const std::int32_t raw = get_raw<F>();
    return static_cast<float>(raw) / F.scale_inverse();
  }

  /// Two fields sharing a range selector: each code is checked in turn like get(), then a range k > 0 whose
  /// codes range k - 1 would hold is rejected as kOutOfRange (the encoder never sends it). Both outputs are
  /// written only when the status is kOk.
  template <RangedPair P>
  void get_ranged(float& a, float& b) {
    const std::int32_t raw_a = get_raw<P.a>();  // raw_max is the same at every range
    const std::int32_t raw_b = get_raw<P.b>();
    const auto k = static_cast<std::uint8_t>(get_bits<P.selector>());
    if (status_ != DecodeStatus::kOk) return;
    if (k > 0 && within_lower_range(P.a, raw_a) && within_lower_range(P.b, raw_b)) {
      status_ = DecodeStatus::kOutOfRange;
      return;
    }
    a = static_cast<float>(raw_a) / RangedPair::at(P.a, k).scale_inverse();
    b = static_cast<float>(raw_b) / RangedPair::at(P.b, k).scale_inverse();
  }

  void reject(DecodeStatus s) {
    if (status_ == DecodeStatus::kOk) status_ = s;
  }

  [[nodiscard]] DecodeStatus status() const { return status_; }

 private:
  /// The field's code, sign-extended and range-checked; 0 once the status is not kOk.
  template <Scaled F>
  [[nodiscard]] std::int32_t get_raw() {
    if (status_ != DecodeStatus::kOk) return 0;
    const std::uint32_t bits = get_bits<Bits{F.start, F.length}>();
    if (bits == F.invalid_code()) {
      status_ = DecodeStatus::kNotFinite;
      return 0;
    }
    std::int32_t raw = static_cast<std::int32_t>(bits);
    if (F.is_signed && (bits & (1u << (F.length - 1u))) != 0u) {
      raw = static_cast<std::int32_t>(bits | ~low_mask(F.length));  // sign-extend
    }
    if (raw > F.raw_max || raw < (F.is_signed ? -F.raw_max : 0)) {
      status_ = DecodeStatus::kOutOfRange;
      return 0;
    }
    return raw;
  }

  std::uint64_t word_;
  DecodeStatus status_ = DecodeStatus::kOk;
};

EncodeStatus finish(MessageKind kind, const Writer& w, std::uint8_t counter, const NodeIds& ids,
                    hal::CanFrame& out) {
  if (!node_ids_valid(ids)) return EncodeStatus::kInvalidNodeIds;
  if (counter > kMaxCounter) return EncodeStatus::kInvalidCounter;
  if (w.status() != EncodeStatus::kOk) return w.status();
  hal::CanFrame f{};
  f.id = frame_id(kind, ids);
  f.dlc = kFrameDlc;
  f.flags = hal::kCanFlagNone;
  store(w.word() | (static_cast<std::uint64_t>(counter) << kCounterShift), f.data);
  f.data[0] = frame_crc(data_id(f.id), f.data);
  out = f;
  return EncodeStatus::kOk;
}

/// Envelope checks, then the reserved-bit check against the message's used bits.
DecodeStatus open(const hal::CanFrame& f, MessageKind kind, const NodeIds& ids, std::uint64_t used,
                  std::uint8_t& counter, std::uint64_t& word) {
  const DecodeStatus s = check_frame(f, kind, ids, counter);
  if (s != DecodeStatus::kOk) return s;
  word = load(f.data);
  if ((word & ~used) != 0u) return DecodeStatus::kReservedBits;
  return DecodeStatus::kOk;
}

template <class Message>
DecodeStatus deliver(const Reader& r, const Message& m, Message& out) {
  if (r.status() == DecodeStatus::kOk) out = m;
  return r.status();
}

}  // namespace

// ---- Identifiers and helpers

std::uint8_t frame_crc(std::uint16_t id, const Data& data) {
  std::uint8_t reg = kCrc8Init;
  reg = crc8_update(reg, static_cast<std::uint8_t>(id & 0xFFu));
  reg = crc8_update(reg, static_cast<std::uint8_t>(id >> 8));
  for (std::size_t i = 1; i < data.size(); ++i) reg = crc8_update(reg, data[i]);
  return static_cast<std::uint8_t>(reg ^ kCrc8XorOut);
}

const char* to_string(EncodeStatus s) {
  switch (s) {
    case EncodeStatus::kOk:
      return "ok";
    case EncodeStatus::kNotFinite:
      return "not_finite";
    case EncodeStatus::kOutOfRange:
      return "out_of_range";
    case EncodeStatus::kInvalidCounter:
      return "invalid_counter";
    case EncodeStatus::kInvalidNodeIds:
      return "invalid_node_ids";
  }
  return "invalid";
}

const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kWrongId:
      return "wrong_id";
    case DecodeStatus::kWrongFormat:
      return "wrong_format";
    case DecodeStatus::kWrongDlc:
      return "wrong_dlc";
    case DecodeStatus::kWrongCrc:
      return "wrong_crc";
    case DecodeStatus::kReservedBits:
      return "reserved_bits";
    case DecodeStatus::kNotFinite:
      return "not_finite";
    case DecodeStatus::kOutOfRange:
      return "out_of_range";
  }
  return "invalid";
}

DecodeStatus check_frame(const hal::CanFrame& f, MessageKind kind, const NodeIds& ids,
                         std::uint8_t& counter) {
  if (f.flags != hal::kCanFlagNone) return DecodeStatus::kWrongFormat;
  const std::uint32_t id = frame_id(kind, ids);
  if (id == kInvalidFrameId || f.id != id) return DecodeStatus::kWrongId;
  if (f.dlc != kFrameDlc) return DecodeStatus::kWrongDlc;
  if (f.data[0] != frame_crc(data_id(f.id), f.data)) return DecodeStatus::kWrongCrc;
  counter = frame_counter(f);
  return DecodeStatus::kOk;
}

// ---- Command

EncodeStatus encode(const Command& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  Writer w;
  const auto code = static_cast<std::uint8_t>(m.code);
  if (code < static_cast<std::uint8_t>(CommandCode::kEnable) ||
      code > static_cast<std::uint8_t>(CommandCode::kEstop))
    w.refuse(EncodeStatus::kOutOfRange);
  w.put_bits<command::kCode>(std::uint32_t{code});
  return finish(MessageKind::kCommand, w, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Command& out, std::uint8_t& counter) {
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, MessageKind::kCommand, ids, command::kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  const std::uint32_t code = r.get_bits<command::kCode>();
  if (code < static_cast<std::uint32_t>(CommandCode::kEnable) ||
      code > static_cast<std::uint32_t>(CommandCode::kEstop))
    r.reject(DecodeStatus::kOutOfRange);
  return deliver(r, Command{static_cast<CommandCode>(code)}, out);
}

// ---- MotorCommand

EncodeStatus encode(const MotorCommand& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  Writer w;
  w.put_ranged<motor_command::kU>(m.u1, m.u2);
  w.put_flag<motor_command::kEnable>(m.enable);
  return finish(MessageKind::kMotorCommand, w, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, MotorCommand& out, std::uint8_t& counter) {
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, MessageKind::kMotorCommand, ids, motor_command::kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  MotorCommand m;
  r.get_ranged<motor_command::kU>(m.u1, m.u2);
  m.enable = r.flag<motor_command::kEnable>();
  return deliver(r, m, out);
}

// ---- MotorFeedback

EncodeStatus encode(const MotorFeedback& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  Writer w;
  if (m.wheel != Wheel::kRight && m.wheel != Wheel::kLeft) w.refuse(EncodeStatus::kOutOfRange);
  w.put_ranged<motor_feedback::kSpeedCurrent>(m.wheel_speed, m.current);
  w.put_bits<motor_feedback::kEncoderCount>(std::uint32_t{m.encoder_count});
  w.put_flag<motor_feedback::kEnabled>(m.enabled);
  w.put_flag<motor_feedback::kFault>(m.fault);
  const MessageKind kind =
      m.wheel == Wheel::kLeft ? MessageKind::kMotorFeedbackLeft : MessageKind::kMotorFeedbackRight;
  return finish(kind, w, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, MotorFeedback& out, std::uint8_t& counter) {
  const bool left = f.id == frame_id(MessageKind::kMotorFeedbackLeft, ids);
  const MessageKind kind = left ? MessageKind::kMotorFeedbackLeft : MessageKind::kMotorFeedbackRight;
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, kind, ids, motor_feedback::kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  MotorFeedback m;
  m.wheel = left ? Wheel::kLeft : Wheel::kRight;
  r.get_ranged<motor_feedback::kSpeedCurrent>(m.wheel_speed, m.current);
  m.encoder_count = static_cast<std::uint16_t>(r.get_bits<motor_feedback::kEncoderCount>());
  m.enabled = r.flag<motor_feedback::kEnabled>();
  m.fault = r.flag<motor_feedback::kFault>();
  return deliver(r, m, out);
}

// ---- Reference

EncodeStatus encode(const Reference& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  Writer w;
  w.put<reference::kV>(m.v);
  w.put<reference::kOmega>(m.omega);
  return finish(MessageKind::kReference, w, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Reference& out, std::uint8_t& counter) {
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, MessageKind::kReference, ids, reference::kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  Reference m;
  m.v = r.get<reference::kV>();
  m.omega = r.get<reference::kOmega>();
  return deliver(r, m, out);
}

// ---- Poses (ReferencePose, TelemetryPose)

namespace {
template <class Pose>
EncodeStatus encode_pose(MessageKind kind, const Pose& m, std::uint8_t counter, const NodeIds& ids,
                         hal::CanFrame& out) {
  Writer w;
  w.put<pose::kX>(m.x);
  w.put<pose::kY>(m.y);
  w.put<pose::kTheta>(m.theta);
  return finish(kind, w, counter, ids, out);
}

template <class Pose>
DecodeStatus decode_pose(MessageKind kind, const hal::CanFrame& f, const NodeIds& ids, Pose& out,
                         std::uint8_t& counter) {
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, kind, ids, pose::kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  Pose m;
  m.x = r.get<pose::kX>();
  m.y = r.get<pose::kY>();
  m.theta = r.get<pose::kTheta>();
  return deliver(r, m, out);
}
}  // namespace

EncodeStatus encode(const ReferencePose& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_pose(MessageKind::kReferencePose, m, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, ReferencePose& out, std::uint8_t& counter) {
  return decode_pose(MessageKind::kReferencePose, f, ids, out, counter);
}

EncodeStatus encode(const TelemetryPose& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_pose(MessageKind::kTelemetryPose, m, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryPose& out, std::uint8_t& counter) {
  return decode_pose(MessageKind::kTelemetryPose, f, ids, out, counter);
}

EncodeStatus encode(const SimTruthPose& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_pose(MessageKind::kSimTruthPose, m, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, SimTruthPose& out, std::uint8_t& counter) {
  return decode_pose(MessageKind::kSimTruthPose, f, ids, out, counter);
}

// ---- Heartbeat

EncodeStatus encode(const Heartbeat& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  Writer w;
  const auto state = static_cast<std::uint8_t>(m.state);
  if (state > static_cast<std::uint8_t>(NodeState::kEstop)) w.refuse(EncodeStatus::kOutOfRange);
  w.put_bits<heartbeat::kState>(std::uint32_t{state});
  if (m.faults > kMaxHeartbeatFaults) w.refuse(EncodeStatus::kOutOfRange);
  w.put_bits<heartbeat::kFaults>(m.faults & kMaxHeartbeatFaults);
  // A wrapping counter: sent modulo the field's span.
  w.put_bits<heartbeat::kInvalidFrames>(std::uint32_t{m.invalid_frames} % kHeartbeatInvalidFramesModulo);
  w.put_bits<heartbeat::kOverruns>(std::uint32_t{m.overruns});
  w.put_bits<heartbeat::kBusOffCount>(std::uint32_t{m.bus_off_count});
  return finish(MessageKind::kHeartbeat, w, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Heartbeat& out, std::uint8_t& counter) {
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, MessageKind::kHeartbeat, ids, heartbeat::kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  Heartbeat m;
  const std::uint32_t state = r.get_bits<heartbeat::kState>();
  if (state > static_cast<std::uint32_t>(NodeState::kEstop)) r.reject(DecodeStatus::kOutOfRange);
  m.state = static_cast<NodeState>(state);
  m.faults = r.get_bits<heartbeat::kFaults>();
  m.invalid_frames = static_cast<std::uint16_t>(r.get_bits<heartbeat::kInvalidFrames>());
  m.overruns = static_cast<std::uint8_t>(r.get_bits<heartbeat::kOverruns>());
  m.bus_off_count = static_cast<std::uint8_t>(r.get_bits<heartbeat::kBusOffCount>());
  return deliver(r, m, out);
}

// ---- Telemetry

EncodeStatus encode(const TelemetryTracking& m, std::uint8_t counter, const NodeIds& ids,
                    hal::CanFrame& out) {
  Writer w;
  w.put<tracking::kEx>(m.e_x);
  w.put<tracking::kEy>(m.e_y);
  w.put<tracking::kEtheta>(m.e_theta);
  return finish(MessageKind::kTelemetryTracking, w, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryTracking& out,
                    std::uint8_t& counter) {
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, MessageKind::kTelemetryTracking, ids, tracking::kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  TelemetryTracking m;
  m.e_x = r.get<tracking::kEx>();
  m.e_y = r.get<tracking::kEy>();
  m.e_theta = r.get<tracking::kEtheta>();
  return deliver(r, m, out);
}

EncodeStatus encode(const TelemetryIdentPose& m, std::uint8_t counter, const NodeIds& ids,
                    hal::CanFrame& out) {
  Writer w;
  w.put<ident_pose::kEx>(m.e_x);
  w.put<ident_pose::kEy>(m.e_y);
  w.put<ident_pose::kEtheta>(m.e_theta);
  return finish(MessageKind::kTelemetryIdentPose, w, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryIdentPose& out,
                    std::uint8_t& counter) {
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, MessageKind::kTelemetryIdentPose, ids, ident_pose::kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  TelemetryIdentPose m;
  m.e_x = r.get<ident_pose::kEx>();
  m.e_y = r.get<ident_pose::kEy>();
  m.e_theta = r.get<ident_pose::kEtheta>();
  return deliver(r, m, out);
}

EncodeStatus encode(const TelemetryIdentDrive& m, std::uint8_t counter, const NodeIds& ids,
                    hal::CanFrame& out) {
  Writer w;
  w.put<ident_drive::kEnu1>(m.e_nu1);
  w.put<ident_drive::kEnu2>(m.e_nu2);
  w.put<ident_drive::kEi1>(m.e_i1);
  w.put<ident_drive::kEi2>(m.e_i2);
  return finish(MessageKind::kTelemetryIdentDrive, w, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryIdentDrive& out,
                    std::uint8_t& counter) {
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, MessageKind::kTelemetryIdentDrive, ids, ident_drive::kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  TelemetryIdentDrive m;
  m.e_nu1 = r.get<ident_drive::kEnu1>();
  m.e_nu2 = r.get<ident_drive::kEnu2>();
  m.e_i1 = r.get<ident_drive::kEi1>();
  m.e_i2 = r.get<ident_drive::kEi2>();
  return deliver(r, m, out);
}

EncodeStatus encode(const TelemetryClf& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  Writer w;
  w.put<clf::kMargin>(m.margin);
  w.put<clf::kLyapunov>(m.lyapunov);
  w.put_flag<clf::kValid>(m.valid);
  w.put_flag<clf::kU1Saturated>(m.u1_saturated);
  w.put_flag<clf::kU2Saturated>(m.u2_saturated);
  return finish(MessageKind::kTelemetryClf, w, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryClf& out, std::uint8_t& counter) {
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, MessageKind::kTelemetryClf, ids, clf::kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  TelemetryClf m;
  m.margin = r.get<clf::kMargin>();
  m.lyapunov = r.get<clf::kLyapunov>();
  m.valid = r.flag<clf::kValid>();
  m.u1_saturated = r.flag<clf::kU1Saturated>();
  m.u2_saturated = r.flag<clf::kU2Saturated>();
  return deliver(r, m, out);
}

// ---- Sync

EncodeStatus encode(const Sync& /*m*/, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return finish(MessageKind::kSync, Writer{}, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Sync& out, std::uint8_t& counter) {
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, MessageKind::kSync, ids, sync_frame::kUsed, counter, word);
  if (s == DecodeStatus::kOk) out = Sync{};
  return s;
}

// ---- TelemetryCycle

EncodeStatus encode(const TelemetryCycle& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  if (m.late > kMaxLateCycles) return EncodeStatus::kOutOfRange;
  Writer w;
  w.put<cycle::kAgeMin>(m.age_min_ms);
  w.put<cycle::kAgeMedian>(m.age_median_ms);
  w.put<cycle::kAgeMax>(m.age_max_ms);
  w.put_bits<cycle::kLate>(std::uint32_t{m.late});
  return finish(MessageKind::kTelemetryCycle, w, counter, ids, out);
}

DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryCycle& out, std::uint8_t& counter) {
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, MessageKind::kTelemetryCycle, ids, cycle::kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  TelemetryCycle m;
  m.age_min_ms = r.get<cycle::kAgeMin>();
  m.age_median_ms = r.get<cycle::kAgeMedian>();
  m.age_max_ms = r.get<cycle::kAgeMax>();
  m.late = static_cast<std::uint16_t>(r.get_bits<cycle::kLate>());
  return deliver(r, m, out);
}

// ---- Any kind

DecodeStatus validate(const hal::CanFrame& f, const NodeIds& ids) {
  std::uint8_t counter = 0;
  switch (identify(f.id, ids)) {
    case MessageKind::kCommand: {
      Command m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kMotorCommand: {
      MotorCommand m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kMotorFeedbackRight:
    case MessageKind::kMotorFeedbackLeft: {
      MotorFeedback m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kReference: {
      Reference m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kReferencePose: {
      ReferencePose m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kHeartbeat: {
      Heartbeat m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kTelemetryPose: {
      TelemetryPose m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kTelemetryTracking: {
      TelemetryTracking m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kTelemetryIdentPose: {
      TelemetryIdentPose m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kTelemetryIdentDrive: {
      TelemetryIdentDrive m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kTelemetryClf: {
      TelemetryClf m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kSimTruthPose: {
      SimTruthPose m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kSync: {
      Sync m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kTelemetryCycle: {
      TelemetryCycle m;
      return decode(f, ids, m, counter);
    }
    case MessageKind::kUnknown:
      break;
  }
  return DecodeStatus::kWrongId;
}

}  // namespace diffbot::protocol

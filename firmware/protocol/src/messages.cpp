#include "diffbot/protocol/messages.hpp"

#include <bit>
#include <cmath>
#include <limits>

#include "diffbot/protocol/crc8.hpp"
#include "diffbot/protocol/fixed_point.hpp"
#include "diffbot/protocol/message_layouts.hpp"

namespace diffbot::protocol {

namespace {

using Data = std::array<std::uint8_t, hal::kCanMaxDlc>;
using layout::Bits;
using layout::low_mask;
using layout::RangedPair;
using layout::Scaled;

constexpr std::uint8_t kCounterShift = 8;
constexpr std::uint8_t kMaxCounter = 15;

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

// ---- The generic codec: one encoder and one decoder, instantiated per message of message_layouts.hpp

using layout::Category;

/// A Check::kFirst field's refusal (kOk for every other field).
template <class F, class S>
[[nodiscard, gnu::always_inline]] inline EncodeStatus check_first(const S& m) {
  if constexpr (F::kCategory == Category::kInteger) {
    if constexpr (F::kCheck == layout::Check::kFirst) {
      if (m.*F::kMember > F::kMax) return EncodeStatus::kOutOfRange;
    }
  }
  return EncodeStatus::kOk;
}

// The per-field steps are always inlined: what stays out of line is the layout-keyed Writer/Reader code,
// shared by every message with the same layout (the three pose messages).
template <class F, class S>
[[gnu::always_inline]] inline void put(Writer& w, const S& m) {
  if constexpr (F::kCategory == Category::kScaled) {
    w.put<F::kLayout>(m.*F::kMember);
  } else if constexpr (F::kCategory == Category::kRanged) {
    w.put_ranged<F::kLayout>(m.*F::kMemberA, m.*F::kMemberB);
  } else if constexpr (F::kCategory == Category::kFlag) {
    w.put_flag<F::kLayout>(m.*F::kMember);
  } else if constexpr (F::kCategory == Category::kEnum) {
    const auto code = static_cast<typename F::Code>(m.*F::kMember);
    bool unknown = false;
    if constexpr (F::kLo > 0) unknown = code < F::kLo;
    if (unknown || code > F::kHi) w.refuse(EncodeStatus::kOutOfRange);
    w.put_bits<F::kLayout>(std::uint32_t{code});
  } else if constexpr (F::kCategory == Category::kInteger) {
    const auto value = m.*F::kMember;
    if constexpr (F::kCheck == layout::Check::kInOrder &&
                  std::numeric_limits<typename F::Type>::max() > F::kMax) {
      if (value > F::kMax) w.refuse(EncodeStatus::kOutOfRange);
    }
    w.put_bits<F::kLayout>(static_cast<std::uint32_t>(value));
  } else {
    static_assert(F::kCategory == Category::kWrapping);
    // Sent modulo 2^length.
    w.put_bits<F::kLayout>(static_cast<std::uint32_t>(m.*F::kMember) & low_mask(F::kLayout.length));
  }
}

template <class F, class S>
[[gnu::always_inline]] inline void get(Reader& r, S& m) {
  if constexpr (F::kCategory == Category::kScaled) {
    m.*F::kMember = r.get<F::kLayout>();
  } else if constexpr (F::kCategory == Category::kRanged) {
    r.get_ranged<F::kLayout>(m.*F::kMemberA, m.*F::kMemberB);
  } else if constexpr (F::kCategory == Category::kFlag) {
    m.*F::kMember = r.flag<F::kLayout>();
  } else if constexpr (F::kCategory == Category::kEnum) {
    const std::uint32_t code = r.get_bits<F::kLayout>();
    bool unknown = false;
    if constexpr (F::kLo > 0) unknown = code < F::kLo;
    if (unknown || code > F::kHi) r.reject(DecodeStatus::kOutOfRange);
    m.*F::kMember = static_cast<typename F::Enum>(code);
  } else if constexpr (F::kCategory == Category::kInteger) {
    const std::uint32_t value = r.get_bits<F::kLayout>();
    if constexpr (F::kMax < low_mask(F::kLayout.length)) {
      if (value > F::kMax) r.reject(DecodeStatus::kOutOfRange);
    }
    m.*F::kMember = static_cast<typename F::Type>(value);
  } else {
    static_assert(F::kCategory == Category::kWrapping);
    m.*F::kMember = static_cast<typename F::Type>(r.get_bits<F::kLayout>());
  }
}

/// The kind a message goes out under.
template <MessageKind K, class S>
[[nodiscard, gnu::always_inline]] inline MessageKind kind_to_send(layout::Kind<K> /*kinds*/, const S& /*m*/,
                                                                  Writer& /*w*/) {
  return K;
}
/// KindOf: the member's value i selects the i-th kind; any other value is refused.
template <auto M, MessageKind... Ks, class S>
[[nodiscard, gnu::always_inline]] inline MessageKind kind_to_send(layout::KindOf<M, Ks...> k, const S& m,
                                                                  Writer& w) {
  const auto value = static_cast<std::size_t>(m.*M);
  MessageKind kind = k.kKinds[0];
  bool known = false;
  std::size_t i = 0;
  ((value == i++ ? void((kind = Ks, known = true)) : void()), ...);
  if (!known) w.refuse(EncodeStatus::kOutOfRange);
  return kind;
}

/// The kind a frame is checked as: for KindOf, the kind whose identifier the frame has among the second and
/// later kinds, else the first.
template <MessageKind K>
[[nodiscard, gnu::always_inline]] inline MessageKind kind_received(layout::Kind<K> /*kinds*/,
                                                                   const hal::CanFrame& /*f*/,
                                                                   const NodeIds& /*ids*/) {
  return K;
}
template <auto M, MessageKind... Ks>
[[nodiscard, gnu::always_inline]] inline MessageKind kind_received(layout::KindOf<M, Ks...> k,
                                                                   const hal::CanFrame& f,
                                                                   const NodeIds& ids) {
  MessageKind kind = k.kKinds[0];
  std::size_t i = 0;
  ((i++ > 0 && f.id == frame_id(Ks, ids) ? void(kind = Ks) : void()), ...);
  return kind;
}

/// KindOf: the member value the received kind gives (its index).
template <MessageKind K, class S>
[[gnu::always_inline]] inline void set_from_kind(layout::Kind<K> /*kinds*/, MessageKind /*kind*/, S& /*m*/) {}
template <auto M, MessageKind... Ks, class S>
[[gnu::always_inline]] inline void set_from_kind(layout::KindOf<M, Ks...> /*kinds*/, MessageKind kind, S& m) {
  std::size_t value = 0;
  std::size_t i = 0;
  ((kind == Ks ? void(value = i) : void(), ++i), ...);
  m.*M = static_cast<layout::MemberType<M>>(value);
}

template <class S, class K, class... F>
EncodeStatus encode_message(layout::Message<S, K, F...> /*message*/, const S& m, std::uint8_t counter,
                            const NodeIds& ids, hal::CanFrame& out) {
  EncodeStatus first = EncodeStatus::kOk;
  ((first = first == EncodeStatus::kOk ? check_first<F>(m) : first), ...);
  if (first != EncodeStatus::kOk) return first;
  Writer w;
  const MessageKind kind = kind_to_send(K{}, m, w);
  (put<F>(w, m), ...);
  return finish(kind, w, counter, ids, out);
}

template <class S, class K, class... F>
DecodeStatus decode_message(layout::Message<S, K, F...> message, const hal::CanFrame& f, const NodeIds& ids,
                            S& out, std::uint8_t& counter) {
  const MessageKind kind = kind_received(K{}, f, ids);
  std::uint64_t word = 0;
  const DecodeStatus s = open(f, kind, ids, message.kUsed, counter, word);
  if (s != DecodeStatus::kOk) return s;
  Reader r(word);
  S m;
  set_from_kind(K{}, kind, m);
  (get<F>(r, m), ...);
  return deliver(r, m, out);
}

/// validate() of one message: decode into a scratch struct.
template <class Message>
DecodeStatus validate_as(const hal::CanFrame& f, const NodeIds& ids) {
  typename Message::Struct m;
  std::uint8_t counter = 0;
  return decode(f, ids, m, counter);
}

using Validator = DecodeStatus (*)(const hal::CanFrame&, const NodeIds&);

template <class... Messages>
constexpr std::array<Validator, kMessageKindCount> validators(layout::MessageList<Messages...> /*all*/) {
  std::array<Validator, kMessageKindCount> table{};
  (
      [&table] {
        for (const MessageKind k : Messages::kKinds)
          table[static_cast<std::size_t>(k)] = &validate_as<Messages>;
      }(),
      ...);
  return table;
}

/// Indexed by kind, every entry set (layout::each_kind_once).
constexpr std::array<Validator, kMessageKindCount> kValidators = validators(layout::AllMessages{});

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

// ---- Messages: each encoder and decoder is the generic one for its message_layouts.hpp entry

EncodeStatus encode(const Command& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_message(layout::CommandMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Command& out, std::uint8_t& counter) {
  return decode_message(layout::CommandMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const MotorCommand& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_message(layout::MotorCommandMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, MotorCommand& out, std::uint8_t& counter) {
  return decode_message(layout::MotorCommandMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const MotorFeedback& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_message(layout::MotorFeedbackMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, MotorFeedback& out, std::uint8_t& counter) {
  return decode_message(layout::MotorFeedbackMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const Reference& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_message(layout::ReferenceMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Reference& out, std::uint8_t& counter) {
  return decode_message(layout::ReferenceMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const ReferencePose& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_message(layout::ReferencePoseMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, ReferencePose& out, std::uint8_t& counter) {
  return decode_message(layout::ReferencePoseMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const Heartbeat& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_message(layout::HeartbeatMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Heartbeat& out, std::uint8_t& counter) {
  return decode_message(layout::HeartbeatMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const TelemetryPose& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_message(layout::TelemetryPoseMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryPose& out, std::uint8_t& counter) {
  return decode_message(layout::TelemetryPoseMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const TelemetryTracking& m, std::uint8_t counter, const NodeIds& ids,
                    hal::CanFrame& out) {
  return encode_message(layout::TelemetryTrackingMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryTracking& out,
                    std::uint8_t& counter) {
  return decode_message(layout::TelemetryTrackingMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const TelemetryIdentPose& m, std::uint8_t counter, const NodeIds& ids,
                    hal::CanFrame& out) {
  return encode_message(layout::TelemetryIdentPoseMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryIdentPose& out,
                    std::uint8_t& counter) {
  return decode_message(layout::TelemetryIdentPoseMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const TelemetryIdentDrive& m, std::uint8_t counter, const NodeIds& ids,
                    hal::CanFrame& out) {
  return encode_message(layout::TelemetryIdentDriveMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryIdentDrive& out,
                    std::uint8_t& counter) {
  return decode_message(layout::TelemetryIdentDriveMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const TelemetryClf& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_message(layout::TelemetryClfMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryClf& out, std::uint8_t& counter) {
  return decode_message(layout::TelemetryClfMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const SimTruthPose& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_message(layout::SimTruthPoseMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, SimTruthPose& out, std::uint8_t& counter) {
  return decode_message(layout::SimTruthPoseMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const Sync& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_message(layout::SyncMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Sync& out, std::uint8_t& counter) {
  return decode_message(layout::SyncMessage{}, f, ids, out, counter);
}

EncodeStatus encode(const TelemetryCycle& m, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out) {
  return encode_message(layout::TelemetryCycleMessage{}, m, counter, ids, out);
}
DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryCycle& out, std::uint8_t& counter) {
  return decode_message(layout::TelemetryCycleMessage{}, f, ids, out, counter);
}

// ---- Any kind

DecodeStatus validate(const hal::CanFrame& f, const NodeIds& ids) {
  const MessageKind kind = identify(f.id, ids);
  if (kind == MessageKind::kUnknown) return DecodeStatus::kWrongId;
  return kValidators[static_cast<std::size_t>(kind)](f, ids);
}

}  // namespace diffbot::protocol

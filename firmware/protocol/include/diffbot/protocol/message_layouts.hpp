#pragma once
/// The payload layout of every diffbot CAN message, written once. One entry per message struct lists its
/// fields in order; each field binds a layout (bit position, length, scale, limits) to the struct member it
/// carries and to its DBC signal name. messages.cpp instantiates every encoder and decoder from these entries
/// (one generic encoder, one generic decoder, a fold over the fields), derives each message's reserved-bit
/// mask from them and dispatches validate() through them; the test support (tests/protocol/message_table.cpp)
/// reads its signal list from them. firmware/protocol/diffbot.dbc describes the same frames, and
/// tests/protocol/dbc_agreement_test.cpp checks the encoders and decoders built from this table against it.
///
/// Field order is check order: an encoder refuses with the first field that refuses (NaN/Inf, out of range,
/// unknown enumerator), a decoder rejects with the first field that rejects; a Check::kFirst field is checked
/// before everything else, the node ids and the counter included.
///
/// Adding a message: its struct, MessageKind, kMessages entry, identify() case and encode/decode declarations
/// in messages.hpp; its entry here, appended to AllMessages; the two forwarding definitions in messages.cpp;
/// the message in diffbot.dbc and its signal-name adapter in tests/protocol/message_table.cpp.

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>
#include <type_traits>

#include "diffbot/protocol/messages.hpp"

namespace diffbot::protocol::layout {

/// Bits 0..7 CRC, 8..11 alive counter: present in every frame.
inline constexpr std::uint64_t kHeaderMask = 0xFFFu;

[[nodiscard]] constexpr std::uint32_t low_mask(std::uint8_t length) {
  return length >= 32 ? 0xFFFFFFFFu : (1u << length) - 1u;
}

[[nodiscard]] constexpr std::uint64_t bits_mask(std::uint8_t start, std::uint8_t length) {
  return static_cast<std::uint64_t>(low_mask(length)) << start;
}

// ---- Layouts (structural types: they are template arguments, so every shift and mask is a constant)

/// A plain bit field (flags, enumerators, integer counters).
struct Bits {
  std::uint8_t start;
  std::uint8_t length;
  [[nodiscard]] constexpr std::uint64_t mask() const { return bits_mask(start, length); }
};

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

// ---- Signals: what a field is, for tools and tests (the codec itself reads the field types below)

enum class SignalType : std::uint8_t { kScaled, kInteger, kFlag, kEnum };

struct Signal {
  const char* name;  ///< the DBC signal name (of range 0 for a ranged field)
  SignalType type;
  std::uint8_t start;
  std::uint8_t length;
  std::int32_t inv_scale;  ///< codes per unit: 1 but for kScaled
  std::int32_t min_code;   ///< the smallest valid code (range 0's for a ranged field)
  std::int32_t max_code;   ///< the largest valid code
  bool ranged;             ///< shares the frame's range selector
};

/// A DBC signal name as a template argument.
template <std::size_t N>
struct Name {
  char text[N];
  // NOLINTNEXTLINE(google-explicit-constructor): converts the string literal in a template argument list
  constexpr Name(const char (&s)[N]) {
    for (std::size_t i = 0; i < N; ++i) text[i] = s[i];
  }
};

template <class T>
struct MemberPointer;
template <class S, class T>
struct MemberPointer<T S::*> {
  using Struct = S;
  using Type = T;
};
template <auto M>
using MemberType = typename MemberPointer<decltype(M)>::Type;

enum class Category : std::uint8_t { kScaled, kRanged, kFlag, kEnum, kInteger, kWrapping };

/// When an integer field's limit is checked: in field order, or before anything else (the node ids and the
/// counter included).
enum class Check : std::uint8_t { kInOrder, kFirst };

// ---- Fields

/// A float member as a fixed-point signal. Encode: NaN/Inf kNotFinite, outside [min, max] kOutOfRange.
/// Decode: the "no valid value" code kNotFinite, other codes outside the span kOutOfRange.
template <Name N, auto M, Scaled L>
struct ScaledField {
  static_assert(std::is_same_v<MemberType<M>, float>);
  static constexpr Category kCategory = Category::kScaled;
  static constexpr auto kMember = M;
  static constexpr Scaled kLayout = L;
  static constexpr std::uint64_t kMask = L.mask();
  static constexpr std::array<Signal, 1> kSignals{
      {{N.text, SignalType::kScaled, L.start, L.length, L.inv_scale, L.is_signed ? -L.raw_max : 0, L.raw_max,
        false}}};
};

/// Two float members sharing a range selector (messages.hpp, "Range selectors"): the encoder picks the
/// smallest range that holds both, the decoder rejects a range the encoder would not have picked.
template <Name NA, auto MA, Name NB, auto MB, RangedPair P>
struct RangedFields {
  static_assert(std::is_same_v<MemberType<MA>, float> && std::is_same_v<MemberType<MB>, float>);
  static_assert(P.valid());
  static constexpr Category kCategory = Category::kRanged;
  static constexpr auto kMemberA = MA;
  static constexpr auto kMemberB = MB;
  static constexpr RangedPair kLayout = P;
  static constexpr std::uint64_t kMask = P.a.mask() | P.b.mask() | P.selector.mask();
  static constexpr std::array<Signal, 2> kSignals{
      {{NA.text, SignalType::kScaled, P.a.start, P.a.length, P.a.inv_scale, -P.a.raw_max, P.a.raw_max, true},
       {NB.text, SignalType::kScaled, P.b.start, P.b.length, P.b.inv_scale, -P.b.raw_max, P.b.raw_max,
        true}}};
};

/// A bool member in one bit.
template <Name N, auto M, std::uint8_t Bit>
struct FlagField {
  static_assert(std::is_same_v<MemberType<M>, bool>);
  static constexpr Category kCategory = Category::kFlag;
  static constexpr auto kMember = M;
  static constexpr Bits kLayout{Bit, 1};
  static constexpr std::uint64_t kMask = kLayout.mask();
  static constexpr std::array<Signal, 1> kSignals{{{N.text, SignalType::kFlag, Bit, 1, 1, 0, 1, false}}};
};

/// An enumeration member whose valid codes are Lo..Hi; other codes are kOutOfRange both ways.
template <Name N, auto M, Bits L, MemberType<M> Lo, MemberType<M> Hi>
struct EnumField {
  using Enum = MemberType<M>;
  using Code = std::underlying_type_t<Enum>;
  static_assert(std::is_enum_v<Enum> && std::is_unsigned_v<Code>);
  static_assert(static_cast<Code>(Lo) <= static_cast<Code>(Hi) &&
                static_cast<Code>(Hi) <= low_mask(L.length));
  static constexpr Category kCategory = Category::kEnum;
  static constexpr auto kMember = M;
  static constexpr Bits kLayout = L;
  static constexpr Code kLo = static_cast<Code>(Lo);
  static constexpr Code kHi = static_cast<Code>(Hi);
  static constexpr std::uint64_t kMask = L.mask();
  static constexpr std::array<Signal, 1> kSignals{
      {{N.text, SignalType::kEnum, L.start, L.length, 1, kLo, kHi, false}}};
};

/// An unsigned integer member of at most Max (kOutOfRange above it, both ways).
template <Name N, auto M, Bits L, std::uint32_t Max = low_mask(L.length), Check C = Check::kInOrder>
struct IntegerField {
  using Type = MemberType<M>;
  static_assert(std::is_unsigned_v<Type> && !std::is_same_v<Type, bool>);
  static_assert(Max <= low_mask(L.length) && Max <= std::numeric_limits<Type>::max());
  static constexpr Category kCategory = Category::kInteger;
  static constexpr auto kMember = M;
  static constexpr Bits kLayout = L;
  static constexpr std::uint32_t kMax = Max;
  static constexpr Check kCheck = C;
  static constexpr std::uint64_t kMask = L.mask();
  static constexpr std::array<Signal, 1> kSignals{
      {{N.text, SignalType::kInteger, L.start, L.length, 1, 0, static_cast<std::int32_t>(Max), false}}};
};

/// A wrapping unsigned counter member, sent modulo 2^length (receivers take differences).
template <Name N, auto M, Bits L>
struct WrappingField {
  using Type = MemberType<M>;
  static_assert(std::is_unsigned_v<Type> && !std::is_same_v<Type, bool>);
  static_assert(std::numeric_limits<Type>::digits >= L.length, "every code must fit the member");
  static constexpr Category kCategory = Category::kWrapping;
  static constexpr auto kMember = M;
  static constexpr Bits kLayout = L;
  static constexpr std::uint64_t kMask = L.mask();
  static constexpr std::array<Signal, 1> kSignals{{{N.text, SignalType::kInteger, L.start, L.length, 1, 0,
                                                    static_cast<std::int32_t>(low_mask(L.length)), false}}};
};

// ---- Which identifier a message goes out under

/// One kind, one identifier.
template <MessageKind K>
struct Kind {
  static constexpr std::array<MessageKind, 1> kKinds{K};
};

/// The value i of member M selects kind Ks[i] (encode: other values are kOutOfRange, checked before every
/// field); decode: the frame's identifier gives the value (the first kind when none of the others match).
template <auto M, MessageKind... Ks>
struct KindOf {
  static_assert(sizeof...(Ks) >= 2);
  static constexpr auto kMember = M;
  static constexpr std::array<MessageKind, sizeof...(Ks)> kKinds{Ks...};
};

// ---- Messages

/// A message: its struct, the kind(s) it goes out under and its fields in check order.
template <class S, class K, class... Fields>
struct Message {
  using Struct = S;
  static constexpr auto kKinds = K::kKinds;
  /// Every bit a field covers, and the header; every other bit is reserved (sent 0, rejected when set).
  static constexpr std::uint64_t kUsed = (kHeaderMask | ... | Fields::kMask);
  static_assert((std::popcount(kHeaderMask) + ... + std::popcount(Fields::kMask)) == std::popcount(kUsed),
                "fields overlap each other or the header");
  /// The signals in bit order.
  static constexpr auto kSignals = [] {
    std::array<Signal, (std::size_t{0} + ... + Fields::kSignals.size())> out{};
    [[maybe_unused]] std::size_t i = 0;  // unused for a message without fields
    ((std::copy(Fields::kSignals.begin(), Fields::kSignals.end(),
                out.begin() + static_cast<std::ptrdiff_t>(i)),
      i += Fields::kSignals.size()),
     ...);
    std::sort(out.begin(), out.end(), [](const Signal& x, const Signal& y) { return x.start < y.start; });
    return out;
  }();

  [[nodiscard]] static constexpr bool carries(MessageKind kind) {
    return std::find(kKinds.begin(), kKinds.end(), kind) != kKinds.end();
  }
};

// Range 0 of the motor frames' scaled fields.
inline constexpr Scaled kU1{16, 16, true, 1000, 32000};
inline constexpr Scaled kU2{32, 16, true, 1000, 32000};
inline constexpr Scaled kWheelSpeed{16, 16, true, 1000, 30000};
inline constexpr Scaled kCurrent{32, 16, true, 2000, 30000};

using CommandMessage =
    Message<Command, Kind<MessageKind::kCommand>,
            EnumField<"code", &Command::code, Bits{16, 8}, CommandCode::kEnable, CommandCode::kEstop>>;

using MotorCommandMessage =
    Message<MotorCommand, Kind<MessageKind::kMotorCommand>,
            RangedFields<"u1", &MotorCommand::u1, "u2", &MotorCommand::u2, RangedPair{kU1, kU2, Bits{13, 2}}>,
            FlagField<"enable", &MotorCommand::enable, 12>>;  // bit 15 stays reserved

static_assert(static_cast<int>(Wheel::kRight) == 0 && static_cast<int>(Wheel::kLeft) == 1);
using MotorFeedbackMessage =
    Message<MotorFeedback,
            KindOf<&MotorFeedback::wheel, MessageKind::kMotorFeedbackRight, MessageKind::kMotorFeedbackLeft>,
            RangedFields<"wheel_speed", &MotorFeedback::wheel_speed, "current", &MotorFeedback::current,
                         RangedPair{kWheelSpeed, kCurrent, Bits{14, 2}}>,
            WrappingField<"encoder_count", &MotorFeedback::encoder_count, Bits{48, 16}>,  // not range-scaled
            FlagField<"enabled", &MotorFeedback::enabled, 12>, FlagField<"fault", &MotorFeedback::fault, 13>>;

using ReferenceMessage =
    Message<Reference, Kind<MessageKind::kReference>,
            ScaledField<"v_r", &Reference::v, Scaled{16, 16, true, 1000, 5000}>,
            ScaledField<"omega_r", &Reference::omega, Scaled{32, 16, true, 1000, 10000}>>;

/// ReferencePose, TelemetryPose and SimTruthPose share one layout.
inline constexpr Scaled kPoseX{16, 16, true, 1000, 32767};
inline constexpr Scaled kPoseY{32, 16, true, 1000, 32767};
inline constexpr Scaled kPoseTheta{48, 16, true, 10000, 31416};
template <class Pose, MessageKind K>
using PoseMessage =
    Message<Pose, Kind<K>, ScaledField<"x", &Pose::x, kPoseX>, ScaledField<"y", &Pose::y, kPoseY>,
            ScaledField<"theta", &Pose::theta, kPoseTheta>>;
using ReferencePoseMessage = PoseMessage<ReferencePose, MessageKind::kReferencePose>;
using TelemetryPoseMessage = PoseMessage<TelemetryPose, MessageKind::kTelemetryPose>;
using SimTruthPoseMessage = PoseMessage<SimTruthPose, MessageKind::kSimTruthPose>;

static_assert(kHeartbeatInvalidFramesModulo == 1u << 12);
using HeartbeatMessage =
    Message<Heartbeat, Kind<MessageKind::kHeartbeat>,
            EnumField<"state", &Heartbeat::state, Bits{12, 4}, NodeState::kBoot, NodeState::kEstop>,
            IntegerField<"faults", &Heartbeat::faults, Bits{16, 20}, kMaxHeartbeatFaults>,
            WrappingField<"invalid_frames", &Heartbeat::invalid_frames, Bits{36, 12}>,
            WrappingField<"overruns", &Heartbeat::overruns, Bits{48, 8}>,
            WrappingField<"bus_off_count", &Heartbeat::bus_off_count, Bits{56, 8}>>;

using TelemetryTrackingMessage =
    Message<TelemetryTracking, Kind<MessageKind::kTelemetryTracking>,
            ScaledField<"e_x", &TelemetryTracking::e_x, Scaled{16, 16, true, 10000, 32767}>,
            ScaledField<"e_y", &TelemetryTracking::e_y, Scaled{32, 16, true, 10000, 32767}>,
            ScaledField<"e_theta", &TelemetryTracking::e_theta, Scaled{48, 16, true, 10000, 32767}>>;

using TelemetryIdentPoseMessage =
    Message<TelemetryIdentPose, Kind<MessageKind::kTelemetryIdentPose>,
            ScaledField<"e_x", &TelemetryIdentPose::e_x, Scaled{16, 16, true, 100000, 32767}>,
            ScaledField<"e_y", &TelemetryIdentPose::e_y, Scaled{32, 16, true, 100000, 32767}>,
            ScaledField<"e_theta", &TelemetryIdentPose::e_theta, Scaled{48, 16, true, 100000, 32767}>>;

using TelemetryIdentDriveMessage =
    Message<TelemetryIdentDrive, Kind<MessageKind::kTelemetryIdentDrive>,
            ScaledField<"e_nu1", &TelemetryIdentDrive::e_nu1, Scaled{16, 12, true, 1000, 2047}>,
            ScaledField<"e_nu2", &TelemetryIdentDrive::e_nu2, Scaled{28, 12, true, 1000, 2047}>,
            ScaledField<"e_i1", &TelemetryIdentDrive::e_i1, Scaled{40, 12, true, 1000, 2047}>,
            ScaledField<"e_i2", &TelemetryIdentDrive::e_i2, Scaled{52, 12, true, 1000, 2047}>>;

using TelemetryClfMessage =
    Message<TelemetryClf, Kind<MessageKind::kTelemetryClf>,
            ScaledField<"margin", &TelemetryClf::margin, Scaled{16, 24, true, 1000000, 4000000}>,
            ScaledField<"lyapunov", &TelemetryClf::lyapunov, Scaled{40, 24, false, 100000, 4000000}>,
            FlagField<"valid", &TelemetryClf::valid, 12>,
            FlagField<"u1_saturated", &TelemetryClf::u1_saturated, 13>,
            FlagField<"u2_saturated", &TelemetryClf::u2_saturated, 14>>;

/// No payload: every bit after the counter is reserved.
using SyncMessage = Message<Sync, Kind<MessageKind::kSync>>;

using TelemetryCycleMessage =
    Message<TelemetryCycle, Kind<MessageKind::kTelemetryCycle>,
            ScaledField<"age_min", &TelemetryCycle::age_min_ms, Scaled{16, 12, false, 100, 4094}>,
            ScaledField<"age_median", &TelemetryCycle::age_median_ms, Scaled{28, 12, false, 100, 4094}>,
            ScaledField<"age_max", &TelemetryCycle::age_max_ms, Scaled{40, 12, false, 100, 4094}>,
            IntegerField<"late", &TelemetryCycle::late, Bits{52, 12}, kMaxLateCycles, Check::kFirst>>;

/// Every message, each once.
template <class... Messages>
struct MessageList {};
using AllMessages =
    MessageList<CommandMessage, MotorCommandMessage, MotorFeedbackMessage, ReferenceMessage,
                ReferencePoseMessage, HeartbeatMessage, TelemetryPoseMessage, TelemetryTrackingMessage,
                TelemetryIdentPoseMessage, TelemetryIdentDriveMessage, TelemetryClfMessage,
                SimTruthPoseMessage, SyncMessage, TelemetryCycleMessage>;

/// The signals of a kind's frame, in bit order (empty for kUnknown and Sync).
template <class... Messages>
[[nodiscard]] constexpr std::span<const Signal> signals(MessageList<Messages...> /*all*/, MessageKind kind) {
  std::span<const Signal> out{};
  ((Messages::carries(kind) ? (out = std::span<const Signal>(Messages::kSignals), 0) : 0), ...);
  return out;
}
[[nodiscard]] constexpr std::span<const Signal> signals(MessageKind kind) {
  return signals(AllMessages{}, kind);
}

/// Every kind is carried by exactly one message.
template <class... Messages>
[[nodiscard]] constexpr bool each_kind_once(MessageList<Messages...> /*all*/) {
  std::array<int, kMessageKindCount> n{};
  (
      [&n] {
        for (const MessageKind k : Messages::kKinds) ++n[static_cast<std::size_t>(k)];
      }(),
      ...);
  return std::all_of(n.begin(), n.end(), [](int c) { return c == 1; });
}
static_assert(each_kind_once(AllMessages{}));

// The header's limits are the layouts' (the DBC has the same; the agreement test checks it).
static_assert(kU1.max() == kMaxVoltage && RangedPair::at(kU1, kMaxRange).max() == kMaxVoltageAnyRange);
static_assert(kWheelSpeed.max() == kMaxWheelSpeed && kCurrent.max() == kMaxCurrent);
static_assert(RangedPair::at(kWheelSpeed, kMaxRange).max() == kMaxWheelSpeedAnyRange &&
              RangedPair::at(kCurrent, kMaxRange).max() == kMaxCurrentAnyRange);
static_assert(kPoseX.max() == kMaxPosition && kPoseTheta.max() == kMaxHeading);

/// The largest physical value of a kind's signal (as Scaled::max() computes it); -1 for no such signal.
[[nodiscard]] constexpr float max_of(MessageKind kind, std::string_view name) {
  for (const Signal& s : signals(kind)) {
    if (name == s.name) return static_cast<float>(s.max_code) / static_cast<float>(s.inv_scale);
  }
  return -1.0f;
}
static_assert(max_of(MessageKind::kReference, "v_r") == kMaxLinearVelocity &&
              max_of(MessageKind::kReference, "omega_r") == kMaxAngularVelocity);
static_assert(max_of(MessageKind::kTelemetryTracking, "e_x") == kMaxTrackingPosition &&
              max_of(MessageKind::kTelemetryTracking, "e_theta") == kMaxTrackingHeading);
static_assert(max_of(MessageKind::kTelemetryIdentPose, "e_x") == kMaxIdentPosition &&
              max_of(MessageKind::kTelemetryIdentPose, "e_theta") == kMaxIdentHeading);
static_assert(max_of(MessageKind::kTelemetryIdentDrive, "e_nu1") == kMaxIdentWheelSpeed &&
              max_of(MessageKind::kTelemetryIdentDrive, "e_i1") == kMaxIdentCurrent);
static_assert(max_of(MessageKind::kTelemetryClf, "margin") == kMaxClfMargin &&
              max_of(MessageKind::kTelemetryClf, "lyapunov") == kMaxLyapunov);
static_assert(max_of(MessageKind::kTelemetryCycle, "age_max") == kMaxCycleAge &&
              max_of(MessageKind::kTelemetryCycle, "late") == static_cast<float>(kMaxLateCycles));
static_assert(max_of(MessageKind::kHeartbeat, "faults") == static_cast<float>(kMaxHeartbeatFaults));

}  // namespace diffbot::protocol::layout

#pragma once
// Test support: every protocol message seen through signal names, so that tests can drive the firmware's
// encoders and decoders generically and compare them with the DBC signal by signal. The field list (names,
// kinds, limits, resolution, ranges) is read from the firmware's layout table (message_layouts.hpp), not
// restated here; the struct <-> signal-name adapters are written by hand, so that a table entry bound to the
// wrong member still disagrees with the DBC. Positions and lengths are not used by the tests: they take them
// from the DBC and from the firmware's behaviour and check that the two agree.

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::protocol::testing {

using Values = std::map<std::string, double>;  ///< signal name -> physical value (flags 0/1, enums by code)

enum class FieldKind { kScaled, kInteger, kFlag, kEnum };

struct Field {
  std::string name;
  FieldKind kind;
  double min;         ///< at range 0
  double max;         ///< at range 0
  double resolution;  ///< one raw step [unit] at range 0
  /// 1, or kRangeCount for a field that shares its frame's range selector (messages.hpp, "Range
  /// selectors"): range k spans 10^k [min, max] at 10^k the resolution.
  int ranges = 1;

  [[nodiscard]] bool ranged() const { return ranges > 1; }
  [[nodiscard]] double factor(int k) const;  ///< 10^k
  [[nodiscard]] double min_at(int k) const { return min * factor(k); }
  [[nodiscard]] double max_at(int k) const { return max * factor(k); }
  [[nodiscard]] double resolution_at(int k) const { return resolution * factor(k); }
  [[nodiscard]] double top_max() const { return max_at(ranges - 1); }  ///< the largest any frame carries
  [[nodiscard]] double top_min() const { return min_at(ranges - 1); }
  /// The DBC signal of range k: the field's name at range 0 (unchanged for tools), name_x10 ... name_x1000.
  [[nodiscard]] std::string signal_name(int k) const;
};

/// The DBC name of a ranged frame's multiplexer signal (the range selector).
inline constexpr const char* kRangeSignal = "range";

struct Codec {
  MessageKind kind;
  std::string name;  ///< DBC message name
  std::vector<Field> fields;
  EncodeStatus (*encode)(const Values& v, std::uint8_t counter, const NodeIds& ids, hal::CanFrame& out);
  DecodeStatus (*decode)(const hal::CanFrame& f, const NodeIds& ids, Values& out, std::uint8_t& counter);

  [[nodiscard]] const Field* field(const std::string& field_name) const;
  [[nodiscard]] bool ranged() const;  ///< has a range selector
  /// The range the encoder must pick for these field values, computed from the fields' spans alone: the
  /// smallest k whose span holds every ranged field (0 for messages without a selector). Values on the grid
  /// of their range, as sample_values() gives them, never round onto a smaller range's edge.
  [[nodiscard]] int range_of(const Values& v) const;
  /// Field values -> DBC signal values: each ranged field under its range's signal name, plus the
  /// selector; other fields as they are.
  [[nodiscard]] Values signal_values(const Values& v) const;
};

/// One entry per MessageKind (both feedback wheels), in MessageKind order.
[[nodiscard]] const std::vector<Codec>& codecs();
[[nodiscard]] const Codec& codec(MessageKind kind);

/// Value sets worth testing for a message: all zero, all minimum, all maximum, alternating extremes and
/// `random` on-grid values. Deterministic for a given generator state. Ranged fields: the extremes are
/// range 0's (so that these frames are the ones the protocol sent before the selector), then the extremes
/// of every range k > 0 and the smallest values that need range k; each random set draws one range for the
/// frame and values on that range's grid.
[[nodiscard]] std::vector<Values> sample_values(const Codec& c, std::mt19937& rng, int random = 8);

/// Valid frames of every message (sample_values through the firmware encoder, counters 0..15 in turn).
[[nodiscard]] std::vector<hal::CanFrame> sample_frames(const NodeIds& ids = {}, unsigned seed = 1,
                                                       int random = 4);

}  // namespace diffbot::protocol::testing

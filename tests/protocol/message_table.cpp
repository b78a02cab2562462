#include "message_table.hpp"

#include "diffbot/protocol/message_layouts.hpp"

#include <cmath>
#include <stdexcept>

namespace diffbot::protocol::testing {

namespace {

double at(const Values& v, const std::string& name) {
  const auto it = v.find(name);
  if (it == v.end()) throw std::invalid_argument("missing value " + name);
  return it->second;
}

float f(const Values& v, const std::string& name) { return static_cast<float>(at(v, name)); }
bool flag(const Values& v, const std::string& name) { return at(v, name) != 0.0; }
template <class T>
T integer(const Values& v, const std::string& name) {
  return static_cast<T>(std::llround(at(v, name)));
}

/// The fields of a kind's frame as the firmware's layout table (message_layouts.hpp) lists them, in bit
/// order. Only names, kinds and limits come from there; the struct <-> name adapters below are written by
/// hand, so a field bound to the wrong member or the wrong bits still disagrees with the DBC.
std::vector<Field> fields_of(MessageKind kind) {
  std::vector<Field> out;
  for (const layout::Signal& s : layout::signals(kind)) {
    const double step = 1.0 / static_cast<double>(s.inv_scale);
    Field fd{s.name, FieldKind::kScaled, static_cast<double>(s.min_code) * step,
             static_cast<double>(s.max_code) * step, step};
    switch (s.type) {
      case layout::SignalType::kScaled:
        break;
      case layout::SignalType::kInteger:
        fd.kind = FieldKind::kInteger;
        break;
      case layout::SignalType::kFlag:
        fd.kind = FieldKind::kFlag;
        break;
      case layout::SignalType::kEnum:
        fd.kind = FieldKind::kEnum;
        break;
    }
    if (s.ranged) fd.ranges = kRangeCount;
    out.push_back(fd);
  }
  return out;
}

template <class M>
DecodeStatus decode_struct(const hal::CanFrame& fr, const NodeIds& ids, M& m, std::uint8_t& counter) {
  return decode(fr, ids, m, counter);
}

MotorFeedback feedback_of(const Values& v, Wheel w) {
  MotorFeedback m;
  m.wheel = w;
  m.wheel_speed = f(v, "wheel_speed");
  m.current = f(v, "current");
  m.encoder_count = integer<std::uint16_t>(v, "encoder_count");
  m.enabled = flag(v, "enabled");
  m.fault = flag(v, "fault");
  return m;
}

template <Wheel W>
DecodeStatus decode_feedback(const hal::CanFrame& fr, const NodeIds& ids, Values& out,
                             std::uint8_t& counter) {
  MotorFeedback m;
  const DecodeStatus s = decode(fr, ids, m, counter);
  if (s != DecodeStatus::kOk) return s;
  if (m.wheel != W) return DecodeStatus::kWrongId;  // the other wheel's frame is not this message
  out = {{"wheel_speed", m.wheel_speed},
         {"current", m.current},
         {"encoder_count", m.encoder_count},
         {"enabled", m.enabled},
         {"fault", m.fault}};
  return s;
}

template <class Pose>
Pose pose_of(const Values& v) {
  Pose p;
  p.x = f(v, "x");
  p.y = f(v, "y");
  p.theta = f(v, "theta");
  return p;
}

template <class Pose>
DecodeStatus decode_pose(const hal::CanFrame& fr, const NodeIds& ids, Values& out, std::uint8_t& counter) {
  Pose p;
  const DecodeStatus s = decode(fr, ids, p, counter);
  if (s == DecodeStatus::kOk) out = {{"x", p.x}, {"y", p.y}, {"theta", p.theta}};
  return s;
}

template <class Error3>
Error3 error3_of(const Values& v) {
  Error3 e;
  e.e_x = f(v, "e_x");
  e.e_y = f(v, "e_y");
  e.e_theta = f(v, "e_theta");
  return e;
}

template <class Error3>
DecodeStatus decode_error3(const hal::CanFrame& fr, const NodeIds& ids, Values& out, std::uint8_t& counter) {
  Error3 e;
  const DecodeStatus s = decode(fr, ids, e, counter);
  if (s == DecodeStatus::kOk) out = {{"e_x", e.e_x}, {"e_y", e.e_y}, {"e_theta", e.e_theta}};
  return s;
}

std::vector<Codec> make_codecs() {
  std::vector<Codec> c;
  c.push_back(Codec{MessageKind::kCommand, "Command", fields_of(MessageKind::kCommand),
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(Command{static_cast<CommandCode>(integer<std::uint8_t>(v, "code"))}, k,
                                    ids, out);
                    },
                    [](const hal::CanFrame& fr, const NodeIds& ids, Values& out, std::uint8_t& k) {
                      Command m;
                      const DecodeStatus s = decode_struct(fr, ids, m, k);
                      if (s == DecodeStatus::kOk) out = {{"code", static_cast<double>(m.code)}};
                      return s;
                    }});
  c.push_back(Codec{MessageKind::kMotorCommand, "MotorCommand", fields_of(MessageKind::kMotorCommand),
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(MotorCommand{f(v, "u1"), f(v, "u2"), flag(v, "enable")}, k, ids, out);
                    },
                    [](const hal::CanFrame& fr, const NodeIds& ids, Values& out, std::uint8_t& k) {
                      MotorCommand m;
                      const DecodeStatus s = decode_struct(fr, ids, m, k);
                      if (s == DecodeStatus::kOk) out = {{"u1", m.u1}, {"u2", m.u2}, {"enable", m.enable}};
                      return s;
                    }});
  const std::vector<Field> feedback_fields = fields_of(MessageKind::kMotorFeedbackRight);
  c.push_back(Codec{MessageKind::kMotorFeedbackRight, "MotorFeedbackRight", feedback_fields,
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(feedback_of(v, Wheel::kRight), k, ids, out);
                    },
                    decode_feedback<Wheel::kRight>});
  c.push_back(Codec{MessageKind::kMotorFeedbackLeft, "MotorFeedbackLeft", feedback_fields,
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(feedback_of(v, Wheel::kLeft), k, ids, out);
                    },
                    decode_feedback<Wheel::kLeft>});
  c.push_back(Codec{MessageKind::kReference, "Reference", fields_of(MessageKind::kReference),
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(Reference{f(v, "v_r"), f(v, "omega_r")}, k, ids, out);
                    },
                    [](const hal::CanFrame& fr, const NodeIds& ids, Values& out, std::uint8_t& k) {
                      Reference m;
                      const DecodeStatus s = decode_struct(fr, ids, m, k);
                      if (s == DecodeStatus::kOk) out = {{"v_r", m.v}, {"omega_r", m.omega}};
                      return s;
                    }});
  const std::vector<Field> pose_fields = fields_of(MessageKind::kReferencePose);
  c.push_back(Codec{MessageKind::kReferencePose, "ReferencePose", pose_fields,
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(pose_of<ReferencePose>(v), k, ids, out);
                    },
                    decode_pose<ReferencePose>});
  c.push_back(Codec{MessageKind::kHeartbeat, "Heartbeat", fields_of(MessageKind::kHeartbeat),
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      Heartbeat m;
                      m.state = static_cast<NodeState>(integer<std::uint8_t>(v, "state"));
                      m.faults = integer<std::uint32_t>(v, "faults");
                      m.invalid_frames = integer<std::uint16_t>(v, "invalid_frames");
                      m.overruns = integer<std::uint8_t>(v, "overruns");
                      m.bus_off_count = integer<std::uint8_t>(v, "bus_off_count");
                      return encode(m, k, ids, out);
                    },
                    [](const hal::CanFrame& fr, const NodeIds& ids, Values& out, std::uint8_t& k) {
                      Heartbeat m;
                      const DecodeStatus s = decode_struct(fr, ids, m, k);
                      if (s == DecodeStatus::kOk)
                        out = {{"state", static_cast<double>(m.state)},
                               {"faults", m.faults},
                               {"invalid_frames", m.invalid_frames},
                               {"overruns", m.overruns},
                               {"bus_off_count", m.bus_off_count}};
                      return s;
                    }});
  c.push_back(Codec{MessageKind::kTelemetryPose, "TelemetryPose", pose_fields,
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(pose_of<TelemetryPose>(v), k, ids, out);
                    },
                    decode_pose<TelemetryPose>});
  c.push_back(Codec{MessageKind::kTelemetryTracking, "TelemetryTracking",
                    fields_of(MessageKind::kTelemetryTracking),
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(error3_of<TelemetryTracking>(v), k, ids, out);
                    },
                    decode_error3<TelemetryTracking>});
  c.push_back(Codec{MessageKind::kTelemetryIdentPose, "TelemetryIdentPose",
                    fields_of(MessageKind::kTelemetryIdentPose),
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(error3_of<TelemetryIdentPose>(v), k, ids, out);
                    },
                    decode_error3<TelemetryIdentPose>});
  c.push_back(Codec{
      MessageKind::kTelemetryIdentDrive, "TelemetryIdentDrive", fields_of(MessageKind::kTelemetryIdentDrive),
      [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
        return encode(TelemetryIdentDrive{f(v, "e_nu1"), f(v, "e_nu2"), f(v, "e_i1"), f(v, "e_i2")}, k, ids,
                      out);
      },
      [](const hal::CanFrame& fr, const NodeIds& ids, Values& out, std::uint8_t& k) {
        TelemetryIdentDrive m;
        const DecodeStatus s = decode_struct(fr, ids, m, k);
        if (s == DecodeStatus::kOk)
          out = {{"e_nu1", m.e_nu1}, {"e_nu2", m.e_nu2}, {"e_i1", m.e_i1}, {"e_i2", m.e_i2}};
        return s;
      }});
  c.push_back(Codec{MessageKind::kTelemetryClf, "TelemetryClf", fields_of(MessageKind::kTelemetryClf),
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      TelemetryClf m;
                      m.margin = f(v, "margin");
                      m.lyapunov = f(v, "lyapunov");
                      m.valid = flag(v, "valid");
                      m.u1_saturated = flag(v, "u1_saturated");
                      m.u2_saturated = flag(v, "u2_saturated");
                      return encode(m, k, ids, out);
                    },
                    [](const hal::CanFrame& fr, const NodeIds& ids, Values& out, std::uint8_t& k) {
                      TelemetryClf m;
                      const DecodeStatus s = decode_struct(fr, ids, m, k);
                      if (s == DecodeStatus::kOk)
                        out = {{"margin", m.margin},
                               {"lyapunov", m.lyapunov},
                               {"valid", m.valid},
                               {"u1_saturated", m.u1_saturated},
                               {"u2_saturated", m.u2_saturated}};
                      return s;
                    }});
  c.push_back(Codec{MessageKind::kSimTruthPose, "SimTruthPose", pose_fields,
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(pose_of<SimTruthPose>(v), k, ids, out);
                    },
                    decode_pose<SimTruthPose>});
  c.push_back(Codec{MessageKind::kSync, "Sync", fields_of(MessageKind::kSync),
                    [](const Values&, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(Sync{}, k, ids, out);
                    },
                    [](const hal::CanFrame& fr, const NodeIds& ids, Values& out, std::uint8_t& k) {
                      Sync m;
                      const DecodeStatus s = decode_struct(fr, ids, m, k);
                      if (s == DecodeStatus::kOk) out = {};  // no signals besides CRC and counter
                      return s;
                    }});
  c.push_back(Codec{MessageKind::kTelemetryCycle, "TelemetryCycle", fields_of(MessageKind::kTelemetryCycle),
                    [](const Values& v, std::uint8_t k, const NodeIds& ids, hal::CanFrame& out) {
                      return encode(TelemetryCycle{f(v, "age_min"), f(v, "age_median"), f(v, "age_max"),
                                                   integer<std::uint16_t>(v, "late")},
                                    k, ids, out);
                    },
                    [](const hal::CanFrame& fr, const NodeIds& ids, Values& out, std::uint8_t& k) {
                      TelemetryCycle m;
                      const DecodeStatus s = decode_struct(fr, ids, m, k);
                      if (s == DecodeStatus::kOk)
                        out = {{"age_min", m.age_min_ms},
                               {"age_median", m.age_median_ms},
                               {"age_max", m.age_max_ms},
                               {"late", m.late}};
                      return s;
                    }});
  return c;
}

/// A random value on the grid of range k of a field (range 0 for unranged fields).
double random_value(const Field& fd, std::mt19937& rng, int k = 0) {
  const double step = fd.resolution_at(k);
  const auto steps = static_cast<long long>(std::llround((fd.max_at(k) - fd.min_at(k)) / step));
  std::uniform_int_distribution<long long> d(0, steps);
  return static_cast<double>(std::llround(fd.min_at(k) / step) + d(rng)) * step;
}

}  // namespace

double Field::factor(int k) const { return std::pow(10.0, k); }

std::string Field::signal_name(int k) const {
  return k == 0 ? name : name + "_x" + std::to_string(std::llround(factor(k)));
}

const Field* Codec::field(const std::string& field_name) const {
  for (const Field& fd : fields) {
    if (fd.name == field_name) return &fd;
  }
  return nullptr;
}

bool Codec::ranged() const {
  for (const Field& fd : fields) {
    if (fd.ranged()) return true;
  }
  return false;
}

int Codec::range_of(const Values& v) const {
  int range = 0;
  for (const Field& fd : fields) {
    if (!fd.ranged()) continue;
    const double x = std::fabs(at(v, fd.name));
    int k = 0;
    // 1e-9 relative: the sample values are doubles on a grid, the limits exact decimal multiples.
    while (k + 1 < fd.ranges && x > fd.max_at(k) * (1.0 + 1e-9)) ++k;
    if (k > range) range = k;
  }
  return range;
}

Values Codec::signal_values(const Values& v) const {
  Values out;
  const int k = range_of(v);
  for (const Field& fd : fields) out[fd.ranged() ? fd.signal_name(k) : fd.name] = at(v, fd.name);
  if (ranged()) out[kRangeSignal] = k;
  return out;
}

const std::vector<Codec>& codecs() {
  static const std::vector<Codec> table = make_codecs();
  return table;
}

const Codec& codec(MessageKind kind) { return codecs().at(static_cast<std::size_t>(kind)); }

std::vector<Values> sample_values(const Codec& c, std::mt19937& rng, int random) {
  std::vector<Values> out;
  Values zero, lo, hi, alt1, alt2;
  bool toggle = false;
  for (const Field& fd : c.fields) {
    const double z = fd.min > 0.0 ? fd.min : 0.0;
    zero[fd.name] = z;
    lo[fd.name] = fd.min;
    hi[fd.name] = fd.max;
    alt1[fd.name] = toggle ? fd.max : fd.min;
    alt2[fd.name] = toggle ? fd.min : fd.max;
    toggle = !toggle;
  }
  out.insert(out.end(), {zero, lo, hi, alt1, alt2});
  if (c.ranged()) {
    for (int k = 1; k < kRangeCount; ++k) {
      // Range k's extremes, and each ranged field alone one range-k step above range k - 1's edge.
      Values top = zero, bottom = zero;
      for (const Field& fd : c.fields) {
        if (!fd.ranged()) continue;
        top[fd.name] = fd.max_at(k);
        bottom[fd.name] = fd.min_at(k);
        Values edge = zero;
        edge[fd.name] = fd.max_at(k - 1) + fd.resolution_at(k);
        out.push_back(edge);
        edge[fd.name] = -edge[fd.name];
        out.push_back(edge);
      }
      out.insert(out.end(), {top, bottom});
    }
  }
  std::uniform_int_distribution<int> range(0, kRangeCount - 1);
  for (int i = 0; i < random; ++i) {
    Values v;
    const int k = c.ranged() ? range(rng) : 0;
    for (const Field& fd : c.fields)
      v[fd.name] = fd.ranged() ? random_value(fd, rng, k) : random_value(fd, rng);
    out.push_back(v);
  }
  return out;
}

std::vector<hal::CanFrame> sample_frames(const NodeIds& ids, unsigned seed, int random) {
  std::mt19937 rng(seed);
  std::vector<hal::CanFrame> frames;
  std::uint8_t counter = 0;
  for (const Codec& c : codecs()) {
    for (const Values& v : sample_values(c, rng, random)) {
      hal::CanFrame fr;
      if (c.encode(v, counter, ids, fr) != EncodeStatus::kOk)
        throw std::logic_error("sample refused: " + c.name);
      frames.push_back(fr);
      counter = static_cast<std::uint8_t>((counter + 1) & 0x0F);
    }
  }
  return frames;
}

}  // namespace diffbot::protocol::testing

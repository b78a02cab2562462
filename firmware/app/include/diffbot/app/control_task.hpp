#pragma once
/// The firmware's 100 Hz control task: read -> update -> write, in one place.
///
///   read:   drain every received frame, check it (decode + E2E), keep the latest usable values per stream
///   update: supervisor, odometry from the wheel feedback, reference integration, the IONC core, limits
///   write:  motor command every tick, heartbeat at 10 Hz, telemetry at 20 Hz
///
/// The task is a template on its CAN backend (the `CanBus` concept): the board's bxCAN driver, SocketCAN on
/// Linux and the simulator's virtual bus each instantiate it, so a tick makes direct calls and no virtual
/// dispatch. Time is passed in (`now_us` on the firmware's own monotonic clock); the task never reads a
/// clock. Interrupts never call into it: the backend queues frames and the task drains them.
///
/// Safety rules. Only fresh, usable reference frames (CRC ok, E2E ok/initial/some-lost, values in range) feed
/// the reference watchdog; a stale or invalid stream brakes actively (zero twist, the controller drives the
/// wheels to rest). Stale feedback, a driver fault or a controller that rejects its input turn the motors
/// off. NaN/Inf/out-of-range values never pass the decoders and are counted per cause. Faults latch until a
/// clear-faults command (supervisor.hpp). Bus-off is recovered at once and counted.
///
/// Contract: configure() at init; tick() is O(1) (bounded by the receive ring of the backend), allocation-
/// free, non-blocking and never throws; call it from the control task only.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "diffbot/app/odometry.hpp"
#include "diffbot/app/supervisor.hpp"
#include "diffbot/core/controller.hpp"
#include "diffbot/core/defaults.hpp"
#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::app {

struct TaskConfig {
  protocol::NodeIds ids{};
  std::uint32_t period_us = 10000;              ///< control period T
  std::uint32_t reference_timeout_us = 250000;  ///< no usable reference for this long: active brake
  /// No usable feedback of a wheel for this long: motors off. Ten feedback periods: on a bus losing 10 % of
  /// its frames that happens about once in 10^10 windows, and a dead driver is still caught within 0.1 s.
  std::uint32_t feedback_timeout_us = 100000;
  std::uint16_t heartbeat_every_ticks = 10;  ///< 10 Hz
  std::uint16_t telemetry_every_ticks = 5;   ///< 20 Hz
  float current_limit = 12.0f;               ///< |i| above this is an overcurrent (informational) [A]
  /// A counter step of up to 4 (three frames lost) still carries fresh data on these streams; larger steps,
  /// steps back and repeats are not used (and are counted).
  /// A counter step of up to 4 (three frames lost) still carries fresh data on these streams; larger steps,
  /// steps back and repeats are not used, and are counted.
  protocol::E2eConfig e2e{4};
  core::IoncSettings<float> controller = core::default_ionc_settings<float>();
  core::TwistLimits<float> limits = core::default_twist_limits<float>();
  OdometrySettings<float> odometry{};
};

/// Counters of everything the task rejected or missed; the heartbeat carries a summary.
struct TaskCounters {
  protocol::DecodeCounters decode{};   ///< rejected frames per decode status
  std::uint32_t unknown_frames = 0;    ///< identifiers that are not ours
  std::uint32_t stale_frames = 0;      ///< intact frames the E2E check did not let through
  std::uint32_t commands_refused = 0;  ///< commands the state did not allow
  std::uint32_t tx_dropped = 0;        ///< frames the backend could not queue
  std::uint32_t bus_off = 0;           ///< bus-off events seen (each recovered)
  std::uint32_t overruns = 0;          ///< ticks reported late by the driver of the task
  std::uint32_t saturated_ticks = 0;
  std::uint32_t ticks = 0;
};

/// The task's view of the last tick, for telemetry, tests and the simulator.
struct TaskStatus {
  SupervisorState supervisor{};
  Actuation actuation = Actuation::kOff;
  std::uint16_t faults = 0;  ///< supervisor faults | informational bits, as in the heartbeat
  core::Vec3<float> pose = core::Vec3<float>::Zero();       ///< odometry
  core::Vec3<float> reference = core::Vec3<float>::Zero();  ///< chi_1delta,k
  core::Twist<float> twist{};                               ///< limited reference twist
  core::IoncOutput<float> control{};                        ///< last controller output (zero when off)
  protocol::MotorCommand command{};                         ///< what was sent this tick
  std::uint64_t feedback_age_us = 0;   ///< age of the older of the two wheels' last usable feedback
  std::uint64_t reference_age_us = 0;  ///< age of the last usable reference
  bool measured = false;               ///< both wheels' feedback arrived this tick
};

template <hal::CanBus Bus, core::TrackingController Controller = core::Ionc<float>>
class ControlTask {
 public:
  using ControllerSettings = typename Controller::Settings;

  /// Validates the configuration, sets up IONC with c.controller. Returns false on an invalid one; the task
  /// then stays idle with kFaultConfig set. Call at init, before the first tick.
  [[nodiscard]] bool configure(const TaskConfig& c) requires std::same_as<Controller, core::Ionc<float>> {
    return configure(c, c.controller);
  }

  /// The same for any controller with its own settings (T is taken from c.period_us).
  [[nodiscard]] bool configure(const TaskConfig& c, const ControllerSettings& controller_settings) {
    config_ok_ = protocol::node_ids_valid(c.ids) && c.period_us > 0 && c.reference_timeout_us > 0 &&
                 c.feedback_timeout_us > 0 && c.heartbeat_every_ticks > 0 && c.telemetry_every_ticks > 0 &&
                 c.current_limit > 0.0f && protocol::e2e_config_valid(c.e2e) &&
                 odometry_settings_valid(c.odometry, c.limits.wheel_speed_max,
                                         static_cast<float>(c.period_us) * 1e-6f);
    ControllerSettings cs = controller_settings;
    cs.T = static_cast<float>(c.period_us) * 1e-6f;
    config_ok_ = config_ok_ && controller_.configure(cs);
    u_max_ = cs.u_max;
    for (auto* r : {&e2e_reference_, &e2e_feedback_[0], &e2e_feedback_[1]})
      config_ok_ = r->configure(c.e2e) && config_ok_;
    config_ = c;
    status_ = TaskStatus{};
    odometry_.reset(core::Vec3<float>::Zero());
    reference_.reset(core::Vec3<float>::Zero());
    info_faults_ = config_ok_ ? std::uint16_t{0} : std::uint16_t{protocol::kFaultConfig};
    filters_set_ = false;
    return config_ok_;
  }

  /// One period. `now_us` is the firmware's monotonic time at the release of this tick.
  void tick(Bus& bus, std::uint64_t now_us) {
    tick_completed_ = false;
    now_us_ = now_us;
    if (!filters_set_) set_filters(bus);
    read(bus);
    update();
    write(bus);
    ++counters_.ticks;
    ++tick_index_;
    tick_completed_ = true;
  }

  /// The last tick ran to completion (the board feeds its watchdog only then, and only when on time).
  [[nodiscard]] bool healthy() const { return tick_completed_ && config_ok_; }

  /// Commands 0 V with the power stage disabled. For shutdown and fault handlers; non-blocking.
  void enter_safe_state(Bus& bus) { send(bus, protocol::MotorCommand{0.0f, 0.0f, false}, motor_counter_); }

  /// The driver of the task reports a missed deadline (the next tick latches kFaultTaskOverrun).
  void report_overrun() {
    overrun_pending_ = true;
    ++counters_.overruns;
  }

  [[nodiscard]] const TaskStatus& status() const { return status_; }
  [[nodiscard]] const TaskCounters& counters() const { return counters_; }
  [[nodiscard]] const TaskConfig& config() const { return config_; }

 private:
  struct WheelFeedback {
    protocol::MotorFeedback value{};
    std::uint64_t last_valid_us = 0;
    bool seen = false;
    bool fresh_this_tick = false;
  };

  void set_filters(Bus& bus) {
    using protocol::MessageKind;
    const MessageKind kinds[] = {MessageKind::kCommand, MessageKind::kMotorFeedbackRight,
                                 MessageKind::kMotorFeedbackLeft, MessageKind::kReference};
    hal::CanFilter filters[4];
    for (unsigned i = 0; i < 4; ++i)
      filters[i] = {protocol::frame_id(kinds[i], config_.ids), hal::kCanStandardIdMask};
    filters_set_ = bus.set_filters(filters, 4);
  }

  // ---- read
  void read(Bus& bus) {
    command_ = Command::kNone;
    for (auto& w : feedback_) w.fresh_this_tick = false;
    if (bus.state() == hal::CanBusState::kBusOff) {
      bus.recover();
      ++counters_.bus_off;
      raise(protocol::kFaultBusOff);
    }
    hal::CanRxFrame rx;
    while (bus.receive(rx)) {
      // Freshness counts from the frame's arrival on this clock (never from the future).
      rx_time_us_ = rx.timestamp_us <= now_us_ ? rx.timestamp_us : now_us_;
      handle(rx.frame);
    }
    for (auto* r : {&e2e_reference_, &e2e_feedback_[0], &e2e_feedback_[1]}) (void)r->on_tick();
    const hal::CanCounters c = bus.counters();
    if (c.rx_overruns != last_rx_overruns_) raise(protocol::kFaultRxOverrun);
    last_rx_overruns_ = c.rx_overruns;
  }

  /// Decodes a frame, runs it through its stream's E2E checker and tells whether its data may be used.
  template <typename Message>
  bool accept(const hal::CanFrame& f, protocol::E2eReceiver& e2e, Message& out,
              protocol::DecodeStatus* status = nullptr) {
    std::uint8_t counter = 0;
    const protocol::DecodeStatus st = protocol::decode(f, config_.ids, out, counter);
    if (status != nullptr) *status = st;
    if (st != protocol::DecodeStatus::kOk) {
      counters_.decode.count(st);
      raise(protocol::kFaultInvalidFrame);
    }
    if (st == protocol::DecodeStatus::kWrongCrc || st == protocol::DecodeStatus::kWrongDlc ||
        st == protocol::DecodeStatus::kWrongFormat || st == protocol::DecodeStatus::kWrongId) {
      if (st == protocol::DecodeStatus::kWrongCrc) (void)e2e.on_frame(counter, false);
      return false;
    }
    const protocol::E2eStatus e = e2e.on_frame(counter, true);
    if (st != protocol::DecodeStatus::kOk) return false;
    if (!protocol::e2e_usable(e)) {
      ++counters_.stale_frames;
      if (e == protocol::E2eStatus::kWrongSequence) raise(protocol::kFaultSequence);
      return false;
    }
    if (e == protocol::E2eStatus::kOkSomeLost) raise(protocol::kFaultSequence);
    return true;
  }

  void handle(const hal::CanFrame& f) {
    using protocol::MessageKind;
    switch (protocol::identify(f.id, config_.ids)) {
      case MessageKind::kCommand: {
        // Several nodes send commands (bench, vision), each with its own counter, so the stream is not
        // sequence-checked. The codes are idempotent; a frame identical to the last one (same code and
        // counter) within the repeat window is a duplicate on the bus: flagged, not acted on twice. An intact
        // e-stop always acts.
        protocol::Command m;
        std::uint8_t counter = 0;
        const protocol::DecodeStatus st = protocol::decode(f, config_.ids, m, counter);
        if (st != protocol::DecodeStatus::kOk) {
          counters_.decode.count(st);
          raise(protocol::kFaultInvalidFrame);
          break;
        }
        const bool repeat = have_last_command_ && f.data == last_command_.data &&
                            rx_time_us_ - last_command_us_ <= kCommandRepeatWindowUs;
        last_command_ = f;
        last_command_us_ = rx_time_us_;
        have_last_command_ = true;
        if (m.code == protocol::CommandCode::kEstop) {
          command_ = Command::kEstop;
        } else if (repeat) {
          ++counters_.stale_frames;
        } else if (command_ != Command::kEstop) {
          command_ = static_cast<Command>(m.code);
        }
        break;
      }
      case MessageKind::kMotorFeedbackRight:
      case MessageKind::kMotorFeedbackLeft: {
        protocol::MotorFeedback m;
        const unsigned w =
            protocol::identify(f.id, config_.ids) == MessageKind::kMotorFeedbackRight ? 0u : 1u;
        if (accept(f, e2e_feedback_[w], m)) {
          feedback_[w].value = m;
          feedback_[w].last_valid_us = rx_time_us_;
          feedback_[w].seen = true;
          feedback_[w].fresh_this_tick = true;
        }
        break;
      }
      case MessageKind::kReference: {
        protocol::Reference m;
        if (accept(f, e2e_reference_, m)) {
          reference_command_ = core::Twist<float>{m.v, m.omega};
          reference_last_valid_us_ = rx_time_us_;
          reference_seen_ = true;
        }
        break;
      }
      default:
        ++counters_.unknown_frames;
        break;
    }
  }

  // ---- update
  [[nodiscard]] bool feedback_fresh() const {
    for (const auto& w : feedback_) {
      if (!w.seen || now_us_ - w.last_valid_us > config_.feedback_timeout_us) return false;
    }
    return true;
  }

  [[nodiscard]] bool reference_fresh() const {
    return reference_seen_ && now_us_ - reference_last_valid_us_ <= config_.reference_timeout_us;
  }

  void update() {
    if (feedback_[0].fresh_this_tick && feedback_[1].fresh_this_tick)
      odometry_.update(feedback_[0].value.encoder_count, feedback_[1].value.encoder_count, config_.odometry);

    SupervisorInputs in;
    in.command = config_ok_ ? command_ : (command_ == Command::kEstop ? Command::kEstop : Command::kNone);
    in.reference_fresh = reference_fresh();
    in.feedback_fresh = feedback_fresh();
    in.driver_fault = feedback_[0].value.fault || feedback_[1].value.fault;
    in.controller_valid = controller_valid_;
    in.overrun = overrun_pending_;
    overrun_pending_ = false;
    const SupervisorResult r = supervise(status_.supervisor, in);
    if (r.command_refused) ++counters_.commands_refused;
    if (command_ == Command::kClearFaults && !r.command_refused)
      info_faults_ = config_ok_ ? std::uint16_t{0} : std::uint16_t{protocol::kFaultConfig};
    if (r.reset_controller) {
      controller_.reset();
      reference_.reset(odometry_.pose());
    }
    status_.supervisor = r.next;
    status_.actuation = actuation(r.next);

    core::BlockState<float> chi;
    chi.pose = odometry_.pose();
    chi.wheel = {feedback_[0].value.wheel_speed, feedback_[1].value.wheel_speed};
    chi.current = {feedback_[0].value.current, feedback_[1].value.current};
    if (chi.current.cwiseAbs().maxCoeff() > config_.current_limit) raise(protocol::kFaultOvercurrent);

    const float T = static_cast<float>(config_.period_us) * 1e-6f;
    if (status_.actuation == Actuation::kOff) {
      reference_.reset(odometry_.pose());
      status_.control = core::IoncOutput<float>{};
      status_.command = protocol::MotorCommand{0.0f, 0.0f, false};
      controller_valid_ = true;
    } else {
      const core::Twist<float> wanted =
          status_.actuation == Actuation::kTrack ? reference_command_ : core::Twist<float>{};
      reference_.update(wanted, config_.limits, T);
      core::IoncInput<float> ci;
      ci.chi = chi;
      ci.reference = reference_.window();
      ci.reference_twist = reference_.twist();
      ci.twist_ahead = reference_.twist_ahead();
      ci.has_twist_ahead = true;
      ci.measured = feedback_[0].fresh_this_tick && feedback_[1].fresh_this_tick;
      status_.control = controller_.step(ci);
      controller_valid_ = status_.control.valid;
      if (status_.control.saturated) ++counters_.saturated_ticks;
      if (status_.control.training.resets > 0) raise(protocol::kFaultEkfReset);
      status_.command =
          protocol::MotorCommand{status_.control.u(0), status_.control.u(1), status_.control.valid};
      reference_.advance();
    }
    status_.pose = odometry_.pose();
    status_.feedback_age_us =
        std::max(now_us_ - feedback_[0].last_valid_us, now_us_ - feedback_[1].last_valid_us);
    status_.reference_age_us = now_us_ - reference_last_valid_us_;
    status_.measured = feedback_[0].fresh_this_tick && feedback_[1].fresh_this_tick;
    status_.reference = reference_.window()[0];
    status_.twist = reference_.twist();
    const std::uint16_t saturation = status_.control.saturated ? protocol::kFaultSaturation : 0;
    status_.faults = static_cast<std::uint16_t>(status_.supervisor.faults | info_faults_ | saturation);
  }

  // ---- write
  template <typename Message>
  void send(Bus& bus, const Message& m, protocol::AliveCounter& counter) {
    hal::CanFrame f;
    if (protocol::encode(m, counter.next(), config_.ids, f) != protocol::EncodeStatus::kOk) {
      raise(protocol::kFaultNonFinite);
      return;
    }
    if (bus.send(f) != hal::CanTxResult::kQueued) {
      ++counters_.tx_dropped;
      raise(protocol::kFaultTxDropped);
    }
  }

  void write(Bus& bus) {
    send(bus, status_.command, motor_counter_);
    if (tick_index_ % config_.heartbeat_every_ticks == 0) {
      protocol::Heartbeat hb;
      hb.state = status_.supervisor.state;
      hb.faults = status_.faults;
      hb.invalid_frames = static_cast<std::uint16_t>(counters_.decode.total() + counters_.stale_frames);
      hb.overruns = static_cast<std::uint8_t>(counters_.overruns);
      hb.bus_off_count = static_cast<std::uint8_t>(counters_.bus_off);
      send(bus, hb, heartbeat_counter_);
    }
    if (tick_index_ % config_.telemetry_every_ticks == 0) write_telemetry(bus);
  }

  void write_telemetry(Bus& bus) {
    const auto& c = status_.control;
    send(bus, protocol::TelemetryPose{status_.pose(0), status_.pose(1), core::wrap_angle(status_.pose(2))},
         telemetry_counters_[0]);
    send(bus,
         protocol::TelemetryTracking{clamp_tel(c.z1(0), protocol::kMaxTrackingPosition),
                                     clamp_tel(c.z1(1), protocol::kMaxTrackingPosition),
                                     clamp_tel(c.z1(2), protocol::kMaxTrackingHeading)},
         telemetry_counters_[1]);
    const auto& e = c.identification_error;
    send(bus,
         protocol::TelemetryIdentPose{clamp_tel(e(0), protocol::kMaxIdentPosition),
                                      clamp_tel(e(1), protocol::kMaxIdentPosition),
                                      clamp_tel(e(2), protocol::kMaxIdentHeading)},
         telemetry_counters_[2]);
    send(bus,
         protocol::TelemetryIdentDrive{
             clamp_tel(e(3), protocol::kMaxIdentWheelSpeed), clamp_tel(e(4), protocol::kMaxIdentWheelSpeed),
             clamp_tel(e(5), protocol::kMaxIdentCurrent), clamp_tel(e(6), protocol::kMaxIdentCurrent)},
         telemetry_counters_[3]);
    protocol::TelemetryClf clf;
    clf.margin = clamp_tel(c.clf_margin, protocol::kMaxClfMargin);
    clf.lyapunov =
        core::clamp(core::clf_value<float>(c.z3, config_.controller.law.P), 0.0f, protocol::kMaxLyapunov);
    clf.valid = c.clf_valid;
    clf.u1_saturated = std::abs(c.u(0)) >= u_max_;
    clf.u2_saturated = std::abs(c.u(1)) >= u_max_;
    send(bus, clf, telemetry_counters_[4]);
  }

  void raise(std::uint16_t bit) { info_faults_ = static_cast<std::uint16_t>(info_faults_ | bit); }

  /// Telemetry is diagnostic: a value beyond its signal's range is sent as the range limit.
  static float clamp_tel(float v, float limit) {
    return std::isfinite(v) ? core::clamp(v, -limit, limit) : 0.0f;
  }

  TaskConfig config_{};
  bool config_ok_ = false;
  bool filters_set_ = false;
  Controller controller_{};
  float u_max_ = 24.0f;
  core::ReferenceGenerator<float> reference_{};
  Odometry<float> odometry_{};
  static constexpr std::uint64_t kCommandRepeatWindowUs = 100000;
  protocol::E2eReceiver e2e_reference_{};
  hal::CanFrame last_command_{};
  std::uint64_t last_command_us_ = 0;
  bool have_last_command_ = false;
  protocol::E2eReceiver e2e_feedback_[2]{};
  protocol::AliveCounter motor_counter_{}, heartbeat_counter_{};
  protocol::AliveCounter telemetry_counters_[5]{};
  WheelFeedback feedback_[2]{};
  core::Twist<float> reference_command_{};
  std::uint64_t reference_last_valid_us_ = 0;
  bool reference_seen_ = false;
  Command command_ = Command::kNone;
  bool controller_valid_ = true;
  bool overrun_pending_ = false;
  bool tick_completed_ = false;
  std::uint16_t info_faults_ = 0;
  std::uint32_t last_rx_overruns_ = 0;
  std::uint64_t now_us_ = 0;
  std::uint64_t rx_time_us_ = 0;
  std::uint64_t tick_index_ = 0;
  TaskStatus status_{};
  TaskCounters counters_{};
};

}  // namespace diffbot::app

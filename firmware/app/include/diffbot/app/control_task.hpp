#pragma once
/// The firmware's 100 Hz control task: read -> update -> write, in one place.
///
///   read:   drain every received frame, check it (decode + E2E), keep the latest usable values per stream;
///           take each wheel's new sample from the drives
///   update: supervisor, odometry from the wheel samples, reference integration, the controller, limits
///   write:  voltage command to the drives every tick, heartbeat and cycle timing at 10 Hz, telemetry at 20
///   Hz
///
/// The task is a template on its two HAL seams: the CAN bus to the companion computer and the bench
/// (`hal::CanBus`: the board's bxCAN, SocketCAN, the simulator's buses) and the wheel drives (`hal::MotorIo`:
/// the motor driver on that same bus, or the software plant of model (1)), and on the tracking controller,
/// whose scalar the whole task computes in. A tick makes direct calls, no virtual dispatch. Time is passed in
/// (`now_us` on the firmware's own monotonic clock); the task never reads a clock. Interrupts never call into
/// it: the backends queue frames and the task drains them.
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
#include <limits>

#include "diffbot/app/cycle_stats.hpp"
#include "diffbot/app/divergence.hpp"
#include "diffbot/app/odometry.hpp"
#include "diffbot/app/supervisor.hpp"
#include "diffbot/core/controller.hpp"
#include "diffbot/core/defaults.hpp"
#include "diffbot/hal/can.hpp"
#include "diffbot/hal/motor_io.hpp"
#include "diffbot/protocol/checked_receive.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::app {

template <typename S = float>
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
  /// The synchronous cycle (the default): at the start of each period the task asks the drives to sample
  /// (begin_period()) and computes once both wheels' samples of that cycle are in, or sync_deadline_us
  /// after the request, whichever comes first (poll()). false: the drives sample on their own timers and
  /// the task ticks on its own release; the age of a sample is then estimated from its arrival.
  bool sync = true;
  /// Set it to the bus's round trip (the Sync out, both feedback frames back): the task then computes at the
  /// same point of every period, and a sample that misses it counts as not measured. 1.5 ms covers three
  /// 8-byte frames at 500 kbit/s and the drives' answer.
  std::uint32_t sync_deadline_us = 1500;
  /// A frame's time from sender to receiver on this bus: a free-running sample's from the drive to the task,
  /// a Sync's from the task to the drives (which sample when it arrives).
  std::uint32_t feedback_transfer_us = 300;
  /// A counter step of up to 4 (three frames lost) still carries fresh data on these streams; larger steps,
  /// steps back and repeats are not used, and are counted.
  protocol::E2eConfig e2e{4};
  core::IoncSettings<S> controller = core::default_ionc_settings<S>();
  core::TwistLimits<S> limits = core::default_twist_limits<S>();
  OdometrySettings<S> odometry{};
  DivergenceSettings<S> divergence{};
};

/// Counters of everything the task rejected or missed; the heartbeat carries a summary.
struct TaskCounters {
  protocol::DecodeCounters decode{};   ///< rejected frames per decode status
  std::uint32_t unknown_frames = 0;    ///< identifiers that are not ours
  hal::MotorIoCounters drives{};       ///< the drives' link, as last read
  std::uint32_t stale_frames = 0;      ///< intact frames the E2E check did not let through
  std::uint32_t commands_refused = 0;  ///< commands the state did not allow
  std::uint32_t tx_dropped = 0;        ///< frames the backend could not queue
  std::uint32_t bus_off = 0;           ///< bus-off events seen (each recovered)
  std::uint32_t overruns = 0;          ///< ticks reported late by the driver of the task
  std::uint32_t saturated_ticks = 0;
  std::uint32_t ticks = 0;
};

/// The task's view of the last tick, for telemetry, tests and the simulator.
template <typename S = float>
struct TaskStatus {
  SupervisorState supervisor{};
  Actuation actuation = Actuation::kOff;
  std::uint32_t faults = 0;  ///< supervisor faults | informational bits, as in the heartbeat
  core::Vec3<S> pose = core::Vec3<S>::Zero();       ///< odometry
  core::Vec3<S> reference = core::Vec3<S>::Zero();  ///< chi_1delta,k
  core::Twist<S> twist{};                           ///< limited reference twist
  core::Twist<S> requested{};                       ///< the twist asked for, before the limits
  core::IoncOutput<S> control{};                    ///< last controller output (zero when off)
  hal::VoltageCommand command{};                    ///< what went to the drives this tick
  std::uint64_t feedback_age_us = 0;   ///< age of the older of the two wheels' last samples at this tick
  std::uint64_t reference_age_us = 0;  ///< age of the last usable reference
  bool measured = false;  ///< both wheels' samples of this cycle (synchronous) or new ones (free-running)
  bool late = false;      ///< synchronous: released by the deadline without both samples of the cycle
  S divergence = S(0);    ///< the pose error as a share of its divergence bound (DivergenceMonitor::ratio)
  CycleSummary cycle{};   ///< sample ages and late ticks over the last window of ticks
};

/// Points of a tick a probe is told about (the emulated MCU counts the instructions between them).
enum class TaskStage : std::uint8_t { kControllerStart, kControllerEnd };

/// The default probe: nothing.
struct NoTaskProbe {
  void operator()(TaskStage) const {}
};

template <hal::CanBus Bus, hal::MotorIo Motors, core::TrackingController Controller = core::Ionc<float>>
class ControlTask {
 public:
  using S = typename Controller::Scalar;
  using Config = TaskConfig<S>;
  using Status = TaskStatus<S>;
  using ControllerSettings = typename Controller::Settings;

  /// Validates the configuration, sets up IONC with c.controller. Returns false on an invalid one; the task
  /// then stays idle with kFaultConfig set. Call at init, before the first tick.
  [[nodiscard]] bool configure(
      const Config& c) requires std::same_as<ControllerSettings, core::IoncSettings<S>> {
    return configure(c, c.controller);
  }

  /// The same for any controller with its own settings (T is taken from c.period_us).
  [[nodiscard]] bool configure(const Config& c, const ControllerSettings& controller_settings) {
    const S T = static_cast<S>(c.period_us) * S(1e-6);
    config_ok_ = protocol::node_ids_valid(c.ids) && c.period_us > 0 && c.reference_timeout_us > 0 &&
                 c.feedback_timeout_us > 0 && c.heartbeat_every_ticks > 0 && c.telemetry_every_ticks > 0 &&
                 c.current_limit > 0.0f && protocol::e2e_config_valid(c.e2e) &&
                 odometry_settings_valid(c.odometry, c.limits.wheel_speed_max, T) &&
                 divergence_settings_valid(c.divergence);
    ControllerSettings cs = controller_settings;
    cs.T = T;
    config_ok_ = config_ok_ && controller_.configure(cs);
    u_max_ = cs.u_max;
    config_ok_ = e2e_reference_.configure(c.e2e) && config_ok_;
    config_ = c;
    status_ = Status{};
    odometry_.reset(core::Vec3<S>::Zero());
    ticks_since_counts_ = 0;
    sub_count_ = sub_count_helps(c.odometry, static_cast<S>(c.limits.wheel_accel_max), T);
    reference_.reset(core::Vec3<S>::Zero());
    divergence_ = DivergenceMonitor<S>{};
    info_faults_ = config_ok_ ? std::uint32_t{0} : std::uint32_t{protocol::kFaultConfig};
    filters_set_ = false;
    return config_ok_;
  }

  /// Synchronous cycle, at the start of each period: asks the drives to sample as the next cycle.
  void begin_period(Motors& motors, std::uint64_t now_us) {
    cycle_ = static_cast<std::uint8_t>((cycle_ + 1u) % hal::kCycleModulo);
    sync_time_us_[cycle_] = now_us;
    cycle_open_ = true;
    if (!motors.sync(cycle_, now_us)) {
      ++counters_.tx_dropped;
      raise(protocol::kFaultTxDropped);
    }
  }

  /// Synchronous cycle, between begin_period() and tick(): takes in what has arrived and tells whether the
  /// computation is due, that is both wheels' samples of this cycle are in, or the deadline after the
  /// request has passed. false while no cycle is open (before begin_period(), after its tick).
  bool poll(Bus& bus, Motors& motors, std::uint64_t now_us) {
    if (!cycle_open_) return false;
    now_us_ = now_us;
    drain(bus, motors);
    collect(motors);
    return cycle_complete() || now_us - sync_time_us_[cycle_] >= config_.sync_deadline_us;
  }

  /// One computation. `now_us` is the firmware's monotonic time: the release of the period (free-running),
  /// or when poll() said it is due (synchronous).
  void tick(Bus& bus, Motors& motors, std::uint64_t now_us) { tick(bus, motors, now_us, NoTaskProbe{}); }

  /// The same, with `probe(stage)` called around the controller step (instruction counts).
  template <typename Probe>
  void tick(Bus& bus, Motors& motors, std::uint64_t now_us, Probe&& probe) {
    tick_completed_ = false;
    now_us_ = now_us;
    if (!filters_set_) set_filters(bus, motors);
    read(bus, motors);
    update(probe);
    write(bus, motors);
    ++counters_.ticks;
    ++tick_index_;
    tick_completed_ = true;
  }

  /// The last tick ran to completion (the board feeds its watchdog only then, and only when on time).
  [[nodiscard]] bool healthy() const { return tick_completed_ && config_ok_; }

  /// Commands 0 V with the power stage disabled. For shutdown and fault handlers; non-blocking.
  void enter_safe_state(Motors& motors) { (void)motors.write(hal::VoltageCommand{}); }

  /// The driver of the task reports a missed deadline (the next tick latches kFaultTaskOverrun).
  void report_overrun() {
    overrun_pending_ = true;
    ++counters_.overruns;
  }

  [[nodiscard]] const Status& status() const { return status_; }
  [[nodiscard]] const TaskCounters& counters() const { return counters_; }
  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] const Controller& controller() const { return controller_; }
  [[nodiscard]] const DivergenceMonitor<S>& divergence() const { return divergence_; }

 private:
  struct WheelFeedback {
    hal::WheelSample value{};
    std::uint64_t sampled_us = 0;  ///< when the drive took it, on this clock (estimated when free-running)
    bool seen = false;
    bool fresh = false;  ///< a new sample since the last tick
  };

  void set_filters(Bus& bus, Motors& motors) {
    using protocol::MessageKind;
    hal::CanFilter filters[2 + hal::kMaxMotorIoFilters];
    filters[0] = {protocol::frame_id(MessageKind::kCommand, config_.ids), hal::kCanStandardIdMask};
    filters[1] = {protocol::frame_id(MessageKind::kReference, config_.ids), hal::kCanStandardIdMask};
    std::size_t n = 2;
    if constexpr (hal::CanMotorIo<Motors>)
      n += std::min(motors.filters(filters + 2), hal::kMaxMotorIoFilters);
    filters_set_ = bus.set_filters(filters, n);
  }

  // ---- read
  void read(Bus& bus, Motors& motors) {
    drain(bus, motors);
    collect(motors);
    (void)e2e_reference_.on_tick();
  }

  /// Every frame that arrived: the drives' to the drives, the rest to the task's streams.
  void drain(Bus& bus, Motors& motors) {
    if (bus.state() == hal::CanBusState::kBusOff) {
      bus.recover();
      ++counters_.bus_off;
      raise(protocol::kFaultBusOff);
    }
    hal::CanRxFrame rx;
    while (bus.receive(rx)) {
      // Freshness counts from the frame's arrival on this clock (never from the future).
      rx_time_us_ = rx.timestamp_us <= now_us_ ? rx.timestamp_us : now_us_;
      rx.timestamp_us = rx_time_us_;
      if constexpr (hal::CanMotorIo<Motors>) {
        if (motors.on_frame(rx)) continue;
      }
      handle(rx.frame);
    }
    const hal::CanCounters c = bus.counters();
    if (c.rx_overruns != last_rx_overruns_) raise(protocol::kFaultRxOverrun);
    last_rx_overruns_ = c.rx_overruns;
  }

  /// The drives' new samples, each with the time it was taken: synchronous, when its cycle was requested;
  /// free-running, its arrival less the transfer time.
  void collect(Motors& motors) {
    for (unsigned w = 0; w < 2; ++w) {
      hal::WheelSample sample;
      if (!motors.take(w, sample)) continue;
      if (sample.received_us > now_us_) sample.received_us = now_us_;
      WheelFeedback& f = feedback_[w];
      f.value = sample;
      const std::uint64_t transfer =
          std::min<std::uint64_t>(sample.received_us, config_.feedback_transfer_us);
      f.sampled_us = config_.sync
                         ? sync_time_us_[sample.cycle % hal::kCycleModulo] + config_.feedback_transfer_us
                         : sample.received_us - transfer;
      if (f.sampled_us > sample.received_us) f.sampled_us = sample.received_us;
      f.seen = true;
      f.fresh = true;
    }
    note_drive_counters(motors.counters());
  }

  /// Both wheels' samples of the open cycle are in.
  [[nodiscard]] bool cycle_complete() const {
    for (const auto& f : feedback_) {
      if (!f.fresh || f.value.cycle != cycle_) return false;
    }
    return true;
  }

  /// The drives' link counts its own rejections; every increment raises the same bits as the task's own.
  void note_drive_counters(const hal::MotorIoCounters& now) {
    const hal::MotorIoCounters& before = counters_.drives;
    if (now.rejected != before.rejected) raise(protocol::kFaultInvalidFrame);
    if (now.sequence_errors != before.sequence_errors) raise(protocol::kFaultSequence);
    if (now.commands_dropped != before.commands_dropped) raise(protocol::kFaultTxDropped);
    counters_.drives = now;
  }

  /// Decodes a frame of one of the task's own streams and tells whether its data may be used.
  template <typename Message>
  bool accept(const hal::CanFrame& f, protocol::E2eReceiver& e2e, Message& out) {
    const protocol::Receipt r = protocol::receive_checked(f, config_.ids, e2e, out);
    if (r.decode != protocol::DecodeStatus::kOk) {
      counters_.decode.count(r.decode);
      raise(protocol::kFaultInvalidFrame);
    } else if (!r.usable) {
      ++counters_.stale_frames;
    }
    if (r.sequence_error()) raise(protocol::kFaultSequence);
    return r.usable;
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
      case MessageKind::kReference: {
        protocol::Reference m;
        if (accept(f, e2e_reference_, m)) {
          reference_command_ = core::Twist<S>{S(m.v), S(m.omega)};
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
      if (!w.seen || now_us_ - w.value.received_us > config_.feedback_timeout_us) return false;
    }
    return true;
  }

  [[nodiscard]] bool reference_fresh() const {
    return reference_seen_ && now_us_ - reference_last_valid_us_ <= config_.reference_timeout_us;
  }

  /// The odometry takes the counts of a measured cycle, resolved within a count where that helps.
  void update_odometry(bool measured) {
    ++ticks_since_counts_;
    if (!measured) return;
    const S none = std::numeric_limits<S>::quiet_NaN();
    const bool sub = sub_count_;
    const core::Vec2<S> speed{sub ? S(feedback_[0].value.speed) : none,
                              sub ? S(feedback_[1].value.speed) : none};
    // The drives sample once per period: the interval is the periods since the last counts.
    const S dt = static_cast<S>(config_.period_us) * S(1e-6) * static_cast<S>(ticks_since_counts_);
    odometry_.update(feedback_[0].value.encoder_count, feedback_[1].value.encoder_count, speed, dt,
                     config_.odometry);
    ticks_since_counts_ = 0;
  }

  /// The supervisor's step on this tick's command, freshness, faults and divergence: the state and what
  /// the motors do.
  void update_supervisor() {
    SupervisorInputs in;
    in.command = config_ok_ ? command_ : (command_ == Command::kEstop ? Command::kEstop : Command::kNone);
    in.reference_fresh = reference_fresh();
    in.feedback_fresh = feedback_fresh();
    in.driver_fault = feedback_[0].value.fault || feedback_[1].value.fault;
    in.controller_valid = controller_valid_;
    in.overrun = overrun_pending_;
    in.diverged = divergence_.tripped();
    overrun_pending_ = false;
    const SupervisorResult r = supervise(status_.supervisor, in);
    if (r.command_refused) ++counters_.commands_refused;
    if (command_ == Command::kClearFaults && !r.command_refused)
      info_faults_ = config_ok_ ? std::uint32_t{0} : std::uint32_t{protocol::kFaultConfig};
    if (r.reset_controller) {
      controller_.reset();
      reference_.reset(odometry_.pose());
    }
    status_.supervisor = r.next;
    status_.actuation = actuation(r.next);
  }

  template <typename Probe>
  void update(Probe& probe) {
    // The controller measures only when both wheels were sampled at one instant: the same cycle.
    const bool measured = config_.sync ? cycle_complete() : feedback_[0].fresh && feedback_[1].fresh;
    status_.late = config_.sync && !measured;
    update_odometry(measured);
    update_supervisor();

    core::BlockState<S> chi;
    chi.pose = odometry_.pose();
    chi.wheel = {S(feedback_[0].value.speed), S(feedback_[1].value.speed)};
    chi.current = {S(feedback_[0].value.current), S(feedback_[1].value.current)};
    if (chi.current.cwiseAbs().maxCoeff() > S(config_.current_limit)) raise(protocol::kFaultOvercurrent);

    const S T = static_cast<S>(config_.period_us) * S(1e-6);
    status_.requested = status_.actuation == Actuation::kTrack ? reference_command_ : core::Twist<S>{};
    if (status_.actuation == Actuation::kOff) {
      reference_.reset(odometry_.pose());
      divergence_.reset();
      status_.control = core::IoncOutput<S>{};
      status_.command = hal::VoltageCommand{};
      controller_valid_ = true;
    } else {
      reference_.update(status_.requested, config_.limits, T);
      core::IoncInput<S> ci;
      ci.chi = chi;
      ci.reference = reference_.window();
      ci.reference_twist = reference_.twist();
      ci.twist_ahead = reference_.twist_ahead();
      ci.has_twist_ahead = true;
      ci.measured = measured;
      // The voltage takes effect when the command reaches the drives: one transfer after now.
      ci.sample_age = static_cast<S>(sample_age_us() + config_.feedback_transfer_us) * S(1e-6);
      probe(TaskStage::kControllerStart);
      status_.control = controller_.step(ci);
      probe(TaskStage::kControllerEnd);
      controller_valid_ = status_.control.valid;
      if (status_.control.saturated) ++counters_.saturated_ticks;
      if (status_.control.training.resets > 0) raise(protocol::kFaultEkfReset);
      status_.command = voltage_command(status_.control);
      (void)divergence_.update(odometry_.pose(), reference_.window()[0], config_.divergence, T);
      reference_.advance();
    }
    status_.pose = odometry_.pose();
    status_.feedback_age_us = sample_age_us();
    status_.reference_age_us = now_us_ - reference_last_valid_us_;
    status_.measured = measured;
    status_.divergence = divergence_.last();
    if (feedback_[0].seen && feedback_[1].seen) cycle_stats_.record(status_.feedback_age_us, status_.late);
    status_.cycle = cycle_stats_.last_window();
    for (auto& f : feedback_) f.fresh = false;
    cycle_open_ = false;
    command_ = Command::kNone;  // acted on: the next tick takes the commands that arrive from now on
    status_.reference = reference_.window()[0];
    status_.twist = reference_.twist();
    const std::uint32_t saturation =
        status_.control.saturated ? std::uint32_t{protocol::kFaultSaturation} : 0u;
    status_.faults = status_.supervisor.faults | info_faults_ | saturation;
  }

  /// How old the older wheel sample is now [us]: the age of the state the controller acts on.
  [[nodiscard]] std::uint64_t sample_age_us() const {
    return now_us_ - std::min(std::min(feedback_[0].sampled_us, feedback_[1].sampled_us), now_us_);
  }

  /// The controller's voltages for the drives; a non-finite one never leaves the task (0 V, stage off).
  hal::VoltageCommand voltage_command(const core::IoncOutput<S>& c) {
    const float u1 = static_cast<float>(c.u(0)), u2 = static_cast<float>(c.u(1));
    if (!std::isfinite(u1) || !std::isfinite(u2)) {
      raise(protocol::kFaultNonFinite);
      return hal::VoltageCommand{};
    }
    return hal::VoltageCommand{u1, u2, c.valid};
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

  void write(Bus& bus, Motors& motors) {
    if (!motors.write(status_.command)) {
      ++counters_.tx_dropped;
      raise(protocol::kFaultTxDropped);
    }
    if (tick_index_ % config_.heartbeat_every_ticks == 0) {
      protocol::Heartbeat hb;
      hb.state = status_.supervisor.state;
      hb.faults = status_.faults;
      const hal::MotorIoCounters& d = counters_.drives;
      hb.invalid_frames = static_cast<std::uint16_t>(counters_.decode.total() + counters_.stale_frames +
                                                     d.rejected + d.stale);
      hb.overruns = static_cast<std::uint8_t>(counters_.overruns);
      hb.bus_off_count = static_cast<std::uint8_t>(counters_.bus_off);
      send(bus, hb, heartbeat_counter_);
      send(bus, cycle_telemetry(status_.cycle), cycle_counter_);
    }
    if (tick_index_ % config_.telemetry_every_ticks == 0) write_telemetry(bus);
  }

  /// The last window of the cycle statistics in the telemetry's units (ms; ages past the range saturate).
  static protocol::TelemetryCycle cycle_telemetry(const CycleSummary& c) {
    const auto ms = [](std::uint32_t us) {
      const float v = static_cast<float>(us) * 0.001f;
      return v < protocol::kMaxCycleAge ? v : protocol::kMaxCycleAge;
    };
    protocol::TelemetryCycle t;
    t.age_min_ms = ms(c.age_min_us);
    t.age_median_ms = ms(c.age_median_us);
    t.age_max_ms = ms(c.age_max_us);
    t.late =
        static_cast<std::uint16_t>(c.late < protocol::kMaxLateCycles ? c.late : protocol::kMaxLateCycles);
    return t;
  }

  void write_telemetry(Bus& bus) {
    const auto& c = status_.control;
    const auto f = [](S v) { return static_cast<float>(v); };
    send(
        bus,
        protocol::TelemetryPose{f(status_.pose(0)), f(status_.pose(1)), f(core::wrap_angle(status_.pose(2)))},
        telemetry_counters_[0]);
    send(bus,
         protocol::TelemetryTracking{clamp_tel(f(c.z1(0)), protocol::kMaxTrackingPosition),
                                     clamp_tel(f(c.z1(1)), protocol::kMaxTrackingPosition),
                                     clamp_tel(f(c.z1(2)), protocol::kMaxTrackingHeading)},
         telemetry_counters_[1]);
    const auto& e = c.identification_error;
    send(bus,
         protocol::TelemetryIdentPose{clamp_tel(f(e(0)), protocol::kMaxIdentPosition),
                                      clamp_tel(f(e(1)), protocol::kMaxIdentPosition),
                                      clamp_tel(f(e(2)), protocol::kMaxIdentHeading)},
         telemetry_counters_[2]);
    send(bus,
         protocol::TelemetryIdentDrive{clamp_tel(f(e(3)), protocol::kMaxIdentWheelSpeed),
                                       clamp_tel(f(e(4)), protocol::kMaxIdentWheelSpeed),
                                       clamp_tel(f(e(5)), protocol::kMaxIdentCurrent),
                                       clamp_tel(f(e(6)), protocol::kMaxIdentCurrent)},
         telemetry_counters_[3]);
    protocol::TelemetryClf clf;
    clf.margin = clamp_tel(f(c.clf_margin), protocol::kMaxClfMargin);
    clf.lyapunov =
        core::clamp(f(core::clf_value<S>(c.z3, config_.controller.law.P)), 0.0f, protocol::kMaxLyapunov);
    clf.valid = c.clf_valid;
    clf.u1_saturated = std::abs(c.u(0)) >= u_max_;
    clf.u2_saturated = std::abs(c.u(1)) >= u_max_;
    send(bus, clf, telemetry_counters_[4]);
  }

  void raise(std::uint32_t bit) { info_faults_ |= bit; }

  /// Telemetry is diagnostic: a value beyond its signal's range is sent as the range limit.
  static float clamp_tel(float v, float limit) {
    return std::isfinite(v) ? core::clamp(v, -limit, limit) : 0.0f;
  }

  Config config_{};
  bool config_ok_ = false;
  bool filters_set_ = false;
  Controller controller_{};
  S u_max_ = S(24);
  core::ReferenceGenerator<S> reference_{};
  Odometry<S> odometry_{};
  std::uint32_t ticks_since_counts_ = 0;
  bool sub_count_ = false;  ///< the odometry resolves the wheels within their counts (sub_count_helps)
  static constexpr std::uint64_t kCommandRepeatWindowUs = 100000;
  protocol::E2eReceiver e2e_reference_{};
  hal::CanFrame last_command_{};
  std::uint64_t last_command_us_ = 0;
  bool have_last_command_ = false;
  protocol::AliveCounter heartbeat_counter_{};
  protocol::AliveCounter cycle_counter_{};
  protocol::AliveCounter telemetry_counters_[5]{};
  WheelFeedback feedback_[2]{};
  core::Twist<S> reference_command_{};
  std::uint64_t reference_last_valid_us_ = 0;
  bool reference_seen_ = false;
  Command command_ = Command::kNone;
  bool controller_valid_ = true;
  bool overrun_pending_ = false;
  bool tick_completed_ = false;
  std::uint32_t info_faults_ = 0;
  DivergenceMonitor<S> divergence_{};
  std::uint32_t last_rx_overruns_ = 0;
  std::uint64_t now_us_ = 0;
  std::uint64_t rx_time_us_ = 0;
  std::uint8_t cycle_ = 0;
  bool cycle_open_ = false;
  std::uint64_t sync_time_us_[hal::kCycleModulo]{};
  CycleStats cycle_stats_{};
  std::uint64_t tick_index_ = 0;
  Status status_{};
  TaskCounters counters_{};
};

}  // namespace diffbot::app

// diffbot-canframe: prints the cansend string of one diffbot message, encoded by the firmware's encoders.
//
//   cansend can0 $(diffbot-canframe reference --v 0.2 --omega 0 --counter 3)
//   diffbot-canframe command estop
//   diffbot-canframe sync --counter 5
//   cansend can0 $(diffbot-canframe vesc-duty --id 10 --duty 0.5)      # VESC frames (vesc.hpp)
//   diffbot-canframe vesc-status --id 11 --erpm 3000 --current 4.2 --duty 0.3
//
// Exit status: 0 printed; 2 bad usage or a value the encoder refuses (the reason is printed).

#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "diffbot/hal/candump.hpp"
#include "diffbot/protocol/messages.hpp"
#include "diffbot/protocol/vesc.hpp"

namespace {

using namespace diffbot;

struct Options {
  unsigned counter = 0;
  unsigned controller = protocol::NodeIds{}.controller;
  unsigned driver = protocol::NodeIds{}.driver;
  unsigned vision = protocol::NodeIds{}.vision;
};

/// The encoder call of the message the subcommand filled: (alive counter, node ids) -> frame.
using Encoder = std::function<protocol::EncodeStatus(std::uint8_t, const protocol::NodeIds&, hal::CanFrame&)>;

/// Every message a subcommand can fill, with the options that are not fields of it; they outlive parsing.
struct Messages {
  protocol::Command command;
  std::string action;
  protocol::MotorCommand motor;
  protocol::MotorFeedback feedback;
  std::string wheel = "right";
  unsigned encoder = 0;
  protocol::Reference reference;
  protocol::ReferencePose reference_pose;
  protocol::Heartbeat heartbeat;
  std::string state = "idle";
  unsigned faults = 0, invalid = 0, overruns = 0, bus_off = 0;
  protocol::TelemetryPose pose;
  protocol::TelemetryTracking tracking;
  protocol::TelemetryIdentPose ident_pose;
  protocol::TelemetryIdentDrive ident_drive;
  protocol::TelemetryClf clf;
  unsigned vesc_id = 0;
  protocol::vesc::SetDuty vesc_duty;
  protocol::vesc::SetCurrent vesc_current;
  protocol::vesc::Status vesc_status;
  protocol::vesc::Status4 vesc_status4;
  protocol::vesc::Status5 vesc_status5;
};

/// A diffbot message's encoder, on the value the subcommand fills.
template <class M>
Encoder native_encoder(const M& m) {
  return [&m](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
    return protocol::encode(m, c, ids, f);
  };
}

/// A VESC message's encoder, on the value and the controller id the subcommand fills.
template <class M>
Encoder vesc_encoder(const M& message, const unsigned& id) {
  return [&message, &id](std::uint8_t, const protocol::NodeIds&, hal::CanFrame& f) {
    return protocol::vesc::encode(message, static_cast<std::uint8_t>(id), f);
  };
}

/// Sets `encode` to m's encoder once the subcommand has been parsed.
template <class M>
void encodes(CLI::App* sub, const M& m, Encoder& encode) {
  sub->callback([&m, &encode] { encode = native_encoder(m); });
}

void add_global_options(CLI::App& app, Options& o) {
  app.add_option("--counter", o.counter, "alive counter 0..15")
      ->check(CLI::Range(0u, 15u))
      ->capture_default_str();
  app.add_option("--controller-id", o.controller, "controller node id 0..15")
      ->check(CLI::Range(0u, 15u))
      ->capture_default_str();
  app.add_option("--driver-id", o.driver, "driver node id 0..15")
      ->check(CLI::Range(0u, 15u))
      ->capture_default_str();
  app.add_option("--vision-id", o.vision, "vision node id 0..15")
      ->check(CLI::Range(0u, 15u))
      ->capture_default_str();
}

/// The frames between the nodes: commands, references and the drive's.
void add_control_messages(CLI::App& app, Messages& m, Encoder& encode) {
  auto* sc = app.add_subcommand("command", "Command frame (to the controller)");
  sc->add_option("action", m.action, "enable | disable | clear-faults | estop")
      ->required()
      ->check(CLI::IsMember({"enable", "disable", "clear-faults", "estop"}));
  sc->callback([&] {
    static const std::map<std::string, protocol::CommandCode> codes{
        {"enable", protocol::CommandCode::kEnable},
        {"disable", protocol::CommandCode::kDisable},
        {"clear-faults", protocol::CommandCode::kClearFaults},
        {"estop", protocol::CommandCode::kEstop}};
    m.command.code = codes.at(m.action);
    encode = native_encoder(m.command);
  });

  auto* mc = app.add_subcommand("motor-command", "Motor voltages (controller -> driver)");
  mc->add_option("--u1", m.motor.u1, "right motor voltage [V]")->required();
  mc->add_option("--u2", m.motor.u2, "left motor voltage [V]")->required();
  mc->add_flag("--enable", m.motor.enable, "enable the power stage");
  encodes(mc, m.motor, encode);

  auto* mf = app.add_subcommand("motor-feedback", "Feedback of one wheel (driver -> controller)");
  mf->add_option("--wheel", m.wheel, "right | left")
      ->check(CLI::IsMember({"right", "left"}))
      ->capture_default_str();
  mf->add_option("--speed", m.feedback.wheel_speed, "wheel speed [rad/s]")->required();
  mf->add_option("--current", m.feedback.current, "motor current [A]")->required();
  mf->add_option("--encoder", m.encoder, "encoder count 0..65535")->check(CLI::Range(0u, 65535u));
  mf->add_flag("--enabled", m.feedback.enabled, "power stage on");
  mf->add_flag("--fault", m.feedback.fault, "driver fault");
  mf->callback([&] {
    m.feedback.wheel = m.wheel == "left" ? protocol::Wheel::kLeft : protocol::Wheel::kRight;
    m.feedback.encoder_count = static_cast<std::uint16_t>(m.encoder);
    encode = native_encoder(m.feedback);
  });

  auto* rf = app.add_subcommand("reference", "Velocity reference (vision -> controller)");
  rf->add_option("--v", m.reference.v, "v_r [m/s]")->required();
  rf->add_option("--omega", m.reference.omega, "omega_r [rad/s]")->required();
  encodes(rf, m.reference, encode);

  auto* rp = app.add_subcommand("reference-pose", "Reference pose (vision -> controller)");
  rp->add_option("--x", m.reference_pose.x, "[m]")->required();
  rp->add_option("--y", m.reference_pose.y, "[m]")->required();
  rp->add_option("--theta", m.reference_pose.theta, "[rad]")->required();
  encodes(rp, m.reference_pose, encode);
}

/// What the controller reports: its heartbeat and its telemetry.
void add_report_messages(CLI::App& app, Messages& m, Encoder& encode) {
  auto* hb = app.add_subcommand("heartbeat", "Controller heartbeat");
  hb->add_option("--state", m.state, "boot | idle | running | fault | estop")
      ->check(CLI::IsMember({"boot", "idle", "running", "fault", "estop"}))
      ->capture_default_str();
  hb->add_option("--faults", m.faults, "fault bits (0x... accepted)")->check(CLI::Range(0u, 1048575u));
  hb->add_option("--invalid-frames", m.invalid, "invalid frame count (mod 4096)")
      ->check(CLI::Range(0u, 4095u));
  hb->add_option("--overruns", m.overruns, "overrun count (mod 256)")->check(CLI::Range(0u, 255u));
  hb->add_option("--bus-off", m.bus_off, "bus-off count (mod 256)")->check(CLI::Range(0u, 255u));
  hb->callback([&] {
    static const std::map<std::string, protocol::NodeState> states{{"boot", protocol::NodeState::kBoot},
                                                                   {"idle", protocol::NodeState::kIdle},
                                                                   {"running", protocol::NodeState::kRunning},
                                                                   {"fault", protocol::NodeState::kFault},
                                                                   {"estop", protocol::NodeState::kEstop}};
    m.heartbeat.state = states.at(m.state);
    m.heartbeat.faults = static_cast<std::uint32_t>(m.faults);
    m.heartbeat.invalid_frames = static_cast<std::uint16_t>(m.invalid);
    m.heartbeat.overruns = static_cast<std::uint8_t>(m.overruns);
    m.heartbeat.bus_off_count = static_cast<std::uint8_t>(m.bus_off);
    encode = native_encoder(m.heartbeat);
  });

  auto* tp = app.add_subcommand("telemetry-pose", "Telemetry: estimated pose");
  tp->add_option("--x", m.pose.x, "[m]")->required();
  tp->add_option("--y", m.pose.y, "[m]")->required();
  tp->add_option("--theta", m.pose.theta, "[rad]")->required();
  encodes(tp, m.pose, encode);

  auto* tt = app.add_subcommand("telemetry-tracking", "Telemetry: tracking error z1");
  tt->add_option("--e-x", m.tracking.e_x, "[m]")->required();
  tt->add_option("--e-y", m.tracking.e_y, "[m]")->required();
  tt->add_option("--e-theta", m.tracking.e_theta, "[rad]")->required();
  encodes(tt, m.tracking, encode);

  auto* ip = app.add_subcommand("telemetry-ident-pose", "Telemetry: identification error, neurons 1..3");
  ip->add_option("--e-x", m.ident_pose.e_x, "[m]")->required();
  ip->add_option("--e-y", m.ident_pose.e_y, "[m]")->required();
  ip->add_option("--e-theta", m.ident_pose.e_theta, "[rad]")->required();
  encodes(ip, m.ident_pose, encode);

  auto* id = app.add_subcommand("telemetry-ident-drive", "Telemetry: identification error, neurons 4..7");
  id->add_option("--e-nu1", m.ident_drive.e_nu1, "[rad/s]")->required();
  id->add_option("--e-nu2", m.ident_drive.e_nu2, "[rad/s]")->required();
  id->add_option("--e-i1", m.ident_drive.e_i1, "[A]")->required();
  id->add_option("--e-i2", m.ident_drive.e_i2, "[A]")->required();
  encodes(id, m.ident_drive, encode);

  auto* tc = app.add_subcommand("telemetry-clf", "Telemetry: CLF monitor");
  tc->add_option("--margin", m.clf.margin, "V_bar")->required();
  tc->add_option("--lyapunov", m.clf.lyapunov, "V")->required();
  tc->add_flag("--valid", m.clf.valid, "margin evaluated");
  tc->add_flag("--u1-saturated", m.clf.u1_saturated, "u1 at the supply limit");
  tc->add_flag("--u2-saturated", m.clf.u2_saturated, "u2 at the supply limit");
  encodes(tc, m.clf, encode);
}

/// The Sync, which opens a control period (after the reports in --help, where it has always been listed).
void add_sync_message(CLI::App& app, Encoder& encode) {
  // No payload: the global --counter (the cycle number modulo 16) and --controller-id are all there is.
  auto* sy = app.add_subcommand("sync", "SYNC: start of a control period (controller -> drivers)");
  sy->callback([&encode] {
    encode = [](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(protocol::Sync{}, c, ids, f);
    };
  });
}

/// VESC frames: the VESC's controller id instead of the node ids, and no alive counter.
void add_vesc_messages(CLI::App& app, Messages& m, Encoder& encode) {
  const auto add_vesc = [&](const char* name, const char* what) {
    auto* sub = app.add_subcommand(name, what);
    sub->add_option("--id", m.vesc_id, "VESC controller id 0..255 (255: every VESC, commands only)")
        ->required()
        ->check(CLI::Range(0u, 255u));
    return sub;
  };

  auto* vd = add_vesc("vesc-duty", "VESC SET_DUTY (0): duty cycle command");
  vd->add_option("--duty", m.vesc_duty.duty, "duty cycle -1..1")->required();
  vd->callback([&m, &encode] { encode = vesc_encoder(m.vesc_duty, m.vesc_id); });

  auto* vc = add_vesc("vesc-current", "VESC SET_CURRENT (1): motor current command");
  vc->add_option("--current", m.vesc_current.current, "motor current [A]")->required();
  vc->callback([&m, &encode] { encode = vesc_encoder(m.vesc_current, m.vesc_id); });

  auto* vs = add_vesc("vesc-status", "VESC STATUS (9): ERPM, motor current, duty");
  vs->add_option("--erpm", m.vesc_status.erpm, "electrical rpm (int32)")->required();
  vs->add_option("--current", m.vesc_status.current, "motor current [A]")->required();
  vs->add_option("--duty", m.vesc_status.duty, "duty cycle -1..1")->required();
  vs->callback([&m, &encode] { encode = vesc_encoder(m.vesc_status, m.vesc_id); });

  auto* v4 = add_vesc("vesc-status4", "VESC STATUS_4 (16): temperatures, input current, PID position");
  v4->add_option("--temp-fet", m.vesc_status4.temp_fet, "power stage temperature [degC]")->required();
  v4->add_option("--temp-motor", m.vesc_status4.temp_motor, "motor temperature [degC]")->required();
  v4->add_option("--current-in", m.vesc_status4.current_in, "input current [A]")->required();
  v4->add_option("--pid-pos", m.vesc_status4.pid_pos, "PID position [deg]")->required();
  v4->callback([&m, &encode] { encode = vesc_encoder(m.vesc_status4, m.vesc_id); });

  auto* v5 = add_vesc("vesc-status5", "VESC STATUS_5 (27): tachometer, input voltage");
  v5->add_option("--tacho", m.vesc_status5.tachometer, "tachometer [1/6 electrical revolution] (int32)")
      ->required();
  v5->add_option("--vin", m.vesc_status5.input_voltage, "input voltage [V]")->required();
  v5->callback([&m, &encode] { encode = vesc_encoder(m.vesc_status5, m.vesc_id); });
}

/// Encodes with the global options and prints the cansend string; 2 when the encoder refuses.
int print_frame(const CLI::App& app, const Options& o, const Encoder& encode) {
  protocol::NodeIds ids;
  ids.controller = static_cast<std::uint8_t>(o.controller);
  ids.driver = static_cast<std::uint8_t>(o.driver);
  ids.vision = static_cast<std::uint8_t>(o.vision);
  hal::CanFrame frame;
  const protocol::EncodeStatus status = encode(static_cast<std::uint8_t>(o.counter), ids, frame);
  if (status != protocol::EncodeStatus::kOk) {
    std::fprintf(stderr, "diffbot-canframe: %s refused: %s\n",
                 app.get_subcommands().front()->get_name().c_str(), protocol::to_string(status));
    return 2;
  }
  std::printf("%s\n", hal::format_frame(frame).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Print the cansend string of a diffbot CAN message"};
  app.require_subcommand(1);
  app.fallthrough();  // --counter and the node ids may follow the message name
  Options o;
  Messages m;
  Encoder encode;  // set by the subcommand given
  add_global_options(app, o);
  add_control_messages(app, m, encode);
  add_report_messages(app, m, encode);
  add_sync_message(app, encode);
  add_vesc_messages(app, m, encode);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e);
    return 2;
  }
  if (!encode) {
    std::fprintf(stderr, "diffbot-canframe: no message given\n");
    return 2;
  }
  return print_frame(app, o, encode);
}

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Print the cansend string of a diffbot CAN message"};
  app.require_subcommand(1);
  app.fallthrough();  // --counter and the node ids may follow the message name
  Options o;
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

  // Each subcommand fills its message and sets `encode` to the matching encoder call.
  std::function<protocol::EncodeStatus(std::uint8_t, const protocol::NodeIds&, hal::CanFrame&)> encode;

  protocol::Command command;
  std::string action;
  auto* sc = app.add_subcommand("command", "Command frame (to the controller)");
  sc->add_option("action", action, "enable | disable | clear-faults | estop")
      ->required()
      ->check(CLI::IsMember({"enable", "disable", "clear-faults", "estop"}));
  sc->callback([&] {
    static const std::map<std::string, protocol::CommandCode> codes{
        {"enable", protocol::CommandCode::kEnable},
        {"disable", protocol::CommandCode::kDisable},
        {"clear-faults", protocol::CommandCode::kClearFaults},
        {"estop", protocol::CommandCode::kEstop}};
    command.code = codes.at(action);
    encode = [&](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(command, c, ids, f);
    };
  });

  protocol::MotorCommand motor;
  auto* mc = app.add_subcommand("motor-command", "Motor voltages (controller -> driver)");
  mc->add_option("--u1", motor.u1, "right motor voltage [V]")->required();
  mc->add_option("--u2", motor.u2, "left motor voltage [V]")->required();
  mc->add_flag("--enable", motor.enable, "enable the power stage");
  mc->callback([&] {
    encode = [&](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(motor, c, ids, f);
    };
  });

  protocol::MotorFeedback feedback;
  std::string wheel = "right";
  unsigned encoder = 0;
  auto* mf = app.add_subcommand("motor-feedback", "Feedback of one wheel (driver -> controller)");
  mf->add_option("--wheel", wheel, "right | left")
      ->check(CLI::IsMember({"right", "left"}))
      ->capture_default_str();
  mf->add_option("--speed", feedback.wheel_speed, "wheel speed [rad/s]")->required();
  mf->add_option("--current", feedback.current, "motor current [A]")->required();
  mf->add_option("--encoder", encoder, "encoder count 0..65535")->check(CLI::Range(0u, 65535u));
  mf->add_flag("--enabled", feedback.enabled, "power stage on");
  mf->add_flag("--fault", feedback.fault, "driver fault");
  mf->callback([&] {
    feedback.wheel = wheel == "left" ? protocol::Wheel::kLeft : protocol::Wheel::kRight;
    feedback.encoder_count = static_cast<std::uint16_t>(encoder);
    encode = [&](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(feedback, c, ids, f);
    };
  });

  protocol::Reference reference;
  auto* rf = app.add_subcommand("reference", "Velocity reference (vision -> controller)");
  rf->add_option("--v", reference.v, "v_r [m/s]")->required();
  rf->add_option("--omega", reference.omega, "omega_r [rad/s]")->required();
  rf->callback([&] {
    encode = [&](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(reference, c, ids, f);
    };
  });

  protocol::ReferencePose reference_pose;
  auto* rp = app.add_subcommand("reference-pose", "Reference pose (vision -> controller)");
  rp->add_option("--x", reference_pose.x, "[m]")->required();
  rp->add_option("--y", reference_pose.y, "[m]")->required();
  rp->add_option("--theta", reference_pose.theta, "[rad]")->required();
  rp->callback([&] {
    encode = [&](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(reference_pose, c, ids, f);
    };
  });

  protocol::Heartbeat heartbeat;
  std::string state = "idle";
  unsigned faults = 0, invalid = 0, overruns = 0, bus_off = 0;
  auto* hb = app.add_subcommand("heartbeat", "Controller heartbeat");
  hb->add_option("--state", state, "boot | idle | running | fault | estop")
      ->check(CLI::IsMember({"boot", "idle", "running", "fault", "estop"}))
      ->capture_default_str();
  hb->add_option("--faults", faults, "fault bits (0x... accepted)")->check(CLI::Range(0u, 1048575u));
  hb->add_option("--invalid-frames", invalid, "invalid frame count (mod 4096)")->check(CLI::Range(0u, 4095u));
  hb->add_option("--overruns", overruns, "overrun count (mod 256)")->check(CLI::Range(0u, 255u));
  hb->add_option("--bus-off", bus_off, "bus-off count (mod 256)")->check(CLI::Range(0u, 255u));
  hb->callback([&] {
    static const std::map<std::string, protocol::NodeState> states{{"boot", protocol::NodeState::kBoot},
                                                                   {"idle", protocol::NodeState::kIdle},
                                                                   {"running", protocol::NodeState::kRunning},
                                                                   {"fault", protocol::NodeState::kFault},
                                                                   {"estop", protocol::NodeState::kEstop}};
    heartbeat.state = states.at(state);
    heartbeat.faults = static_cast<std::uint32_t>(faults);
    heartbeat.invalid_frames = static_cast<std::uint16_t>(invalid);
    heartbeat.overruns = static_cast<std::uint8_t>(overruns);
    heartbeat.bus_off_count = static_cast<std::uint8_t>(bus_off);
    encode = [&](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(heartbeat, c, ids, f);
    };
  });

  protocol::TelemetryPose pose;
  auto* tp = app.add_subcommand("telemetry-pose", "Telemetry: estimated pose");
  tp->add_option("--x", pose.x, "[m]")->required();
  tp->add_option("--y", pose.y, "[m]")->required();
  tp->add_option("--theta", pose.theta, "[rad]")->required();
  tp->callback([&] {
    encode = [&](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(pose, c, ids, f);
    };
  });

  protocol::TelemetryTracking tracking;
  auto* tt = app.add_subcommand("telemetry-tracking", "Telemetry: tracking error z1");
  tt->add_option("--e-x", tracking.e_x, "[m]")->required();
  tt->add_option("--e-y", tracking.e_y, "[m]")->required();
  tt->add_option("--e-theta", tracking.e_theta, "[rad]")->required();
  tt->callback([&] {
    encode = [&](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(tracking, c, ids, f);
    };
  });

  protocol::TelemetryIdentPose ident_pose;
  auto* ip = app.add_subcommand("telemetry-ident-pose", "Telemetry: identification error, neurons 1..3");
  ip->add_option("--e-x", ident_pose.e_x, "[m]")->required();
  ip->add_option("--e-y", ident_pose.e_y, "[m]")->required();
  ip->add_option("--e-theta", ident_pose.e_theta, "[rad]")->required();
  ip->callback([&] {
    encode = [&](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(ident_pose, c, ids, f);
    };
  });

  protocol::TelemetryIdentDrive ident_drive;
  auto* id = app.add_subcommand("telemetry-ident-drive", "Telemetry: identification error, neurons 4..7");
  id->add_option("--e-nu1", ident_drive.e_nu1, "[rad/s]")->required();
  id->add_option("--e-nu2", ident_drive.e_nu2, "[rad/s]")->required();
  id->add_option("--e-i1", ident_drive.e_i1, "[A]")->required();
  id->add_option("--e-i2", ident_drive.e_i2, "[A]")->required();
  id->callback([&] {
    encode = [&](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(ident_drive, c, ids, f);
    };
  });

  protocol::TelemetryClf clf;
  auto* tc = app.add_subcommand("telemetry-clf", "Telemetry: CLF monitor");
  tc->add_option("--margin", clf.margin, "V_bar")->required();
  tc->add_option("--lyapunov", clf.lyapunov, "V")->required();
  tc->add_flag("--valid", clf.valid, "margin evaluated");
  tc->add_flag("--u1-saturated", clf.u1_saturated, "u1 at the supply limit");
  tc->add_flag("--u2-saturated", clf.u2_saturated, "u2 at the supply limit");
  tc->callback([&] {
    encode = [&](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(clf, c, ids, f);
    };
  });

  // No payload: the global --counter (the cycle number modulo 16) and --controller-id are all there is.
  auto* sy = app.add_subcommand("sync", "SYNC: start of a control period (controller -> drivers)");
  sy->callback([&] {
    encode = [](std::uint8_t c, const protocol::NodeIds& ids, hal::CanFrame& f) {
      return protocol::encode(protocol::Sync{}, c, ids, f);
    };
  });

  // VESC frames: the VESC's controller id instead of the node ids, and no alive counter.
  namespace vesc = protocol::vesc;
  unsigned vesc_id = 0;
  const auto add_vesc = [&](const char* name, const char* what) {
    auto* sub = app.add_subcommand(name, what);
    sub->add_option("--id", vesc_id, "VESC controller id 0..255 (255: every VESC, commands only)")
        ->required()
        ->check(CLI::Range(0u, 255u));
    return sub;
  };
  const auto vesc_encoder = [&](const auto& message) {
    return [&message, &vesc_id](std::uint8_t, const protocol::NodeIds&, hal::CanFrame& f) {
      return vesc::encode(message, static_cast<std::uint8_t>(vesc_id), f);
    };
  };

  vesc::SetDuty vesc_duty;
  auto* vd = add_vesc("vesc-duty", "VESC SET_DUTY (0): duty cycle command");
  vd->add_option("--duty", vesc_duty.duty, "duty cycle -1..1")->required();
  vd->callback([&] { encode = vesc_encoder(vesc_duty); });

  vesc::SetCurrent vesc_current;
  auto* vc = add_vesc("vesc-current", "VESC SET_CURRENT (1): motor current command");
  vc->add_option("--current", vesc_current.current, "motor current [A]")->required();
  vc->callback([&] { encode = vesc_encoder(vesc_current); });

  vesc::Status vesc_status;
  auto* vs = add_vesc("vesc-status", "VESC STATUS (9): ERPM, motor current, duty");
  vs->add_option("--erpm", vesc_status.erpm, "electrical rpm (int32)")->required();
  vs->add_option("--current", vesc_status.current, "motor current [A]")->required();
  vs->add_option("--duty", vesc_status.duty, "duty cycle -1..1")->required();
  vs->callback([&] { encode = vesc_encoder(vesc_status); });

  vesc::Status4 vesc_status4;
  auto* v4 = add_vesc("vesc-status4", "VESC STATUS_4 (16): temperatures, input current, PID position");
  v4->add_option("--temp-fet", vesc_status4.temp_fet, "power stage temperature [degC]")->required();
  v4->add_option("--temp-motor", vesc_status4.temp_motor, "motor temperature [degC]")->required();
  v4->add_option("--current-in", vesc_status4.current_in, "input current [A]")->required();
  v4->add_option("--pid-pos", vesc_status4.pid_pos, "PID position [deg]")->required();
  v4->callback([&] { encode = vesc_encoder(vesc_status4); });

  vesc::Status5 vesc_status5;
  auto* v5 = add_vesc("vesc-status5", "VESC STATUS_5 (27): tachometer, input voltage");
  v5->add_option("--tacho", vesc_status5.tachometer, "tachometer [1/6 electrical revolution] (int32)")
      ->required();
  v5->add_option("--vin", vesc_status5.input_voltage, "input voltage [V]")->required();
  v5->callback([&] { encode = vesc_encoder(vesc_status5); });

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

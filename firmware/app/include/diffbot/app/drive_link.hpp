#pragma once
/// The task's drive seam: "the two drives" on the task's CAN bus, speaking the protocol the configuration
/// names. Native (native_drives.hpp): our MotorCommand/MotorFeedback with E2E and the Sync cycle. VESC
/// (vesc_drives.hpp): off-the-shelf VESC controllers, free-running status, plausibility checks.
///
/// DriveLink holds both links and picks one at configure(), every call going to it through a switch: for the
/// programs that choose at run time (diffbot-fw --drive, the simulator). The board image is built with one
/// link and instantiates the task with it directly (configure_drive_link()), so its tick has no
/// switch. A further drive family (CANopen CiA 402) is a third link and a third enumerator here. Same
/// contract as the links: O(1), allocation-free, non-blocking.

#include <cstddef>
#include <cstdint>

#include "diffbot/app/native_drives.hpp"
#include "diffbot/app/vesc_drives.hpp"
#include "diffbot/hal/can.hpp"
#include "diffbot/hal/motor_io.hpp"

namespace diffbot::app {

enum class DriveProtocol : std::uint8_t { kNative, kVesc };

struct DriveLinkConfig {
  DriveProtocol protocol = DriveProtocol::kNative;
  protocol::NodeIds ids{};     ///< native
  protocol::E2eConfig e2e{4};  ///< native
  VescConfig vesc{};           ///< VESC
};

/// The drive protocol's own timing: native drives answer the Sync, VESCs send on their own timers.
[[nodiscard]] constexpr bool drive_protocol_syncs(DriveProtocol p) { return p == DriveProtocol::kNative; }

/// One link chosen at compile time, configured from the same DriveLinkConfig: false when the configuration
/// names the other protocol or the link refuses its settings.
template <hal::CanBus Bus>
[[nodiscard]] bool configure_drive_link(NativeDrives<Bus>& link, const DriveLinkConfig& c) {
  return c.protocol == DriveProtocol::kNative && link.configure(c.ids, c.e2e);
}
template <hal::CanBus Bus>
[[nodiscard]] bool configure_drive_link(VescDrives<Bus>& link, const DriveLinkConfig& c) {
  return c.protocol == DriveProtocol::kVesc && link.configure(c.vesc);
}

/// Both links, one picked at configure() (the host's run-time choice).
template <hal::CanBus Bus>
class DriveLink {
 public:
  explicit DriveLink(Bus& bus) : native_(bus), vesc_(bus) {}

  /// Returns false on an invalid configuration of the chosen link.
  [[nodiscard]] bool configure(const DriveLinkConfig& c) {
    protocol_ = c.protocol;
    return c.protocol == DriveProtocol::kVesc ? configure_drive_link(vesc_, c)
                                              : configure_drive_link(native_, c);
  }

  bool on_frame(const hal::CanRxFrame& rx) {
    return protocol_ == DriveProtocol::kVesc ? vesc_.on_frame(rx) : native_.on_frame(rx);
  }
  bool take(unsigned wheel, hal::WheelSample& out) {
    return protocol_ == DriveProtocol::kVesc ? vesc_.take(wheel, out) : native_.take(wheel, out);
  }
  bool write(const hal::VoltageCommand& c) {
    return protocol_ == DriveProtocol::kVesc ? vesc_.write(c) : native_.write(c);
  }
  bool sync(std::uint8_t cycle, std::uint64_t now_us) {
    return protocol_ == DriveProtocol::kVesc ? vesc_.sync(cycle, now_us) : native_.sync(cycle, now_us);
  }
  std::size_t filters(hal::CanFilter* out) const {
    return protocol_ == DriveProtocol::kVesc ? vesc_.filters(out) : native_.filters(out);
  }
  [[nodiscard]] hal::MotorIoCounters counters() const {
    return protocol_ == DriveProtocol::kVesc ? vesc_.counters() : native_.counters();
  }
  [[nodiscard]] const protocol::DecodeCounters& decode_counters() const {
    return protocol_ == DriveProtocol::kVesc ? vesc_.decode_counters() : native_.decode_counters();
  }

  [[nodiscard]] DriveProtocol protocol() const { return protocol_; }
  [[nodiscard]] const NativeDrives<Bus>& native() const { return native_; }
  [[nodiscard]] const VescDrives<Bus>& vesc() const { return vesc_; }

 private:
  NativeDrives<Bus> native_;
  VescDrives<Bus> vesc_;
  DriveProtocol protocol_ = DriveProtocol::kNative;
};

}  // namespace diffbot::app

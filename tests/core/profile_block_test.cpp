// The robot profile's stored block (core/profile_block.hpp): CRC-32 against zlib's check value, the round
// trip of every shipped profile, and each refusal.
#include "diffbot/core/profile_block.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "diffbot/config/robot_profile_file.hpp"

namespace {

using namespace diffbot;
using core::ProfileBlock;
using core::ProfileBlockStatus;
using core::ProfileField;

core::RobotProfile<float> to_float(const core::RobotProfile<double>& d) {
  core::RobotProfile<float> f{};
  for (std::size_t i = 0; i < core::kProfileFields; ++i) {
    const auto k = static_cast<ProfileField>(i);
    core::profile_value(f, k) = static_cast<float>(core::profile_value(d, k));
  }
  f.given = d.given;
  return f;
}

core::RobotProfile<float> paper() {
  return to_float(
      config::load_robot_profile(std::string(DIFFBOT_SOURCE_DIR) + "/firmware/profiles/paper.yaml").profile);
}

void reseal(ProfileBlock& b) {  // a valid CRC over edited bytes
  const std::uint32_t crc = core::crc32_ieee(b.data(), core::kProfileBlockCrcOffset);
  for (std::size_t i = 0; i < 4; ++i)
    b[core::kProfileBlockCrcOffset + i] = static_cast<std::uint8_t>((crc >> (8 * i)) & 0xFFu);
}

TEST(ProfileBlock, Crc32IsZlibs) {
  const std::string check = "123456789";
  EXPECT_EQ(core::crc32_ieee(reinterpret_cast<const std::uint8_t*>(check.data()), check.size()), 0xCBF43926u);
  EXPECT_EQ(core::crc32_ieee(nullptr, 0), 0u);
  static_assert(core::crc32_ieee(std::array<std::uint8_t, 1>{{'a'}}.data(), 1) == 0xE8B7BE43u);
}

TEST(ProfileBlock, EveryShippedProfileRoundTripsBitForBit) {
  for (const char* stem : {"paper", "small_indoor", "mid_9kg", "heavy_100kg", "geometry_only"}) {
    SCOPED_TRACE(stem);
    const core::RobotProfile<float> p = to_float(
        config::load_robot_profile(std::string(DIFFBOT_SOURCE_DIR) + "/firmware/profiles/" + stem + ".yaml")
            .profile);
    ProfileBlock b{};
    core::encode_profile_block(p, b);
    core::RobotProfile<float> back{};
    back.given = 0xdeadu;
    const core::ProfileBlockResult r = core::decode_profile_block(b, back);
    ASSERT_EQ(r.status, ProfileBlockStatus::kOk);
    EXPECT_EQ(back.given, p.given);
    for (std::size_t i = 0; i < core::kProfileFields; ++i) {
      const auto f = static_cast<ProfileField>(i);
      EXPECT_EQ(std::bit_cast<std::uint32_t>(core::profile_value(back, f)),
                std::bit_cast<std::uint32_t>(core::profile_value(p, f)))
          << core::field_info(f).name;
    }
  }
}

TEST(ProfileBlock, TheLayoutIsTheDocumentedOne) {
  const core::RobotProfile<float> p = paper();
  ProfileBlock b{};
  core::encode_profile_block(p, b);
  EXPECT_EQ(b.size(), 112u);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 4), "DBRP");
  EXPECT_EQ(b[4] | (b[5] << 8), core::kRobotProfileSchema);
  EXPECT_EQ(b[6] | (b[7] << 8), 24);
  EXPECT_EQ(static_cast<std::uint32_t>(b[8] | (b[9] << 8) | (b[10] << 16) | (b[11] << 24)), 0xFFFFFFu);
  // R = 0.75f = 0x3F400000, the first field, little-endian.
  EXPECT_EQ(b[12], 0x00);
  EXPECT_EQ(b[13], 0x00);
  EXPECT_EQ(b[14], 0x40);
  EXPECT_EQ(b[15], 0x3F);
  const std::uint32_t crc = core::crc32_ieee(b.data(), 108);
  EXPECT_EQ(static_cast<std::uint32_t>(b[108] | (b[109] << 8) | (b[110] << 16)) |
                (static_cast<std::uint32_t>(b[111]) << 24),
            crc);
}

TEST(ProfileBlock, EachDamageIsRefusedAndLeavesTheProfileAlone) {
  const core::RobotProfile<float> p = paper();
  ProfileBlock good{};
  core::encode_profile_block(p, good);
  const auto decode = [](const ProfileBlock& b) {
    core::RobotProfile<float> out{};
    out.given = 0x5u;
    const core::ProfileBlockResult r = core::decode_profile_block(b, out);
    if (r.status != ProfileBlockStatus::kOk) {
      EXPECT_EQ(out.given, 0x5u);  // untouched
    }
    return r;
  };

  ProfileBlock b = good;
  b[0] = 0xFF;
  EXPECT_EQ(decode(b).status, ProfileBlockStatus::kBadMagic);
  ProfileBlock erased{};
  erased.fill(0xFF);
  EXPECT_EQ(decode(erased).status, ProfileBlockStatus::kBadMagic);

  b = good;
  b[4] = static_cast<std::uint8_t>(core::kRobotProfileSchema + 1);
  reseal(b);
  EXPECT_EQ(decode(b).status, ProfileBlockStatus::kBadSchemaVersion);
  b = good;
  b[6] = 23;
  reseal(b);
  EXPECT_EQ(decode(b).status, ProfileBlockStatus::kBadSchemaVersion);

  for (std::size_t at : {std::size_t{8}, std::size_t{20}, std::size_t{107}, std::size_t{108}}) {
    b = good;
    b[at] ^= 0x01;
    EXPECT_EQ(decode(b).status, ProfileBlockStatus::kBadCrc) << "byte " << at;
  }

  b = good;
  b[11] = 0x80;  // bit 31
  reseal(b);
  EXPECT_EQ(decode(b).status, ProfileBlockStatus::kBadGivenBits);

  core::RobotProfile<float> bad = p;
  bad.params.mc = -3.0f;
  core::encode_profile_block(bad, b);
  core::ProfileBlockResult r = decode(b);
  EXPECT_EQ(r.status, ProfileBlockStatus::kFieldOutOfRange);
  EXPECT_EQ(r.field, ProfileField::kMc);
  bad = p;
  bad.left_sign = 0.5f;
  bad.limits.v_max = std::numeric_limits<float>::quiet_NaN();
  core::encode_profile_block(bad, b);
  r = decode(b);
  EXPECT_EQ(r.status, ProfileBlockStatus::kFieldOutOfRange);
  EXPECT_EQ(r.field, ProfileField::kLeftSign);  // the first in table order
  bad = p;
  bad.limits.wheel_accel_max = std::numeric_limits<float>::infinity();
  core::encode_profile_block(bad, b);
  r = decode(b);
  EXPECT_EQ(r.status, ProfileBlockStatus::kFieldOutOfRange);
  EXPECT_EQ(r.field, ProfileField::kWheelAccelMax);
}

TEST(ProfileBlock, EncodesAndDecodesAtCompileTime) {
  constexpr auto round_trip = [] {
    core::RobotProfile<float> p{};
    p.given = 0x7u;
    ProfileBlock b{};
    core::encode_profile_block(p, b);
    core::RobotProfile<float> q{};
    return core::decode_profile_block(b, q).status == ProfileBlockStatus::kOk && q.given == 0x7u &&
           q.params.KT == p.params.KT;
  };
  static_assert(round_trip());
}

}  // namespace

#pragma once
/// The robot profile as a fixed-size binary block, for the board's non-volatile storage
/// (docs/robot_profile.md, "Storing a profile"). Little-endian throughout:
///
///   offset  size  field
///        0     4  magic "DBRP" (0x44 0x42 0x52 0x50)
///        4     2  schema version (kRobotProfileSchema)
///        6     2  number of fields (kProfileFields)
///        8     4  the given bits (RobotProfile::given)
///       12    96  the 24 fields as IEEE-754 float32, in the order of kProfileFieldTable
///      108     4  CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of bytes 0-107
///
/// No allocation, no exceptions; constexpr.

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

#include "diffbot/core/robot_profile.hpp"

namespace diffbot::core {

inline constexpr std::array<std::uint8_t, 4> kProfileBlockMagic = {0x44, 0x42, 0x52, 0x50};  // "DBRP"
inline constexpr std::size_t kProfileBlockFieldsOffset = 12;
inline constexpr std::size_t kProfileBlockCrcOffset = kProfileBlockFieldsOffset + 4 * kProfileFields;
inline constexpr std::size_t kProfileBlockSize = kProfileBlockCrcOffset + 4;
static_assert(kProfileBlockSize == 112);

using ProfileBlock = std::array<std::uint8_t, kProfileBlockSize>;

enum class ProfileBlockStatus : std::uint8_t {
  kOk,
  kBadMagic,          ///< not a profile block (erased or foreign storage)
  kBadSchemaVersion,  ///< another schema version or field count than this firmware's
  kBadCrc,            ///< the CRC does not match the bytes before it
  kBadGivenBits,      ///< given bits beyond the fields
  kFieldOutOfRange,   ///< a field outside its range (kProfileFieldTable); the result names it
};

struct ProfileBlockResult {
  ProfileBlockStatus status = ProfileBlockStatus::kOk;
  ProfileField field = ProfileField::kCount;  ///< kFieldOutOfRange: the first such field
};

/// CRC-32 of IEEE 802.3 (polynomial 0x04C11DB7 reflected, initial and final XOR 0xFFFFFFFF), as zlib's
/// crc32(): "123456789" gives 0xCBF43926. Bitwise: 8 steps per byte, no table.
[[nodiscard]] constexpr std::uint32_t crc32_ieee(const std::uint8_t* data, std::size_t n) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int b = 0; b < 8; ++b) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

namespace profile_block_detail {

constexpr void put_u16(ProfileBlock& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v & 0xFFu);
  b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}

constexpr void put_u32(ProfileBlock& b, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
}

[[nodiscard]] constexpr std::uint16_t get_u16(const ProfileBlock& b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}

[[nodiscard]] constexpr std::uint32_t get_u32(const ProfileBlock& b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(b[at + i]) << (8 * i);
  return v;
}

}  // namespace profile_block_detail

/// The block of profile p (every field, given or not, and the given bits).
constexpr void encode_profile_block(const RobotProfile<float>& p, ProfileBlock& out) {
  using namespace profile_block_detail;
  for (std::size_t i = 0; i < kProfileBlockMagic.size(); ++i) out[i] = kProfileBlockMagic[i];
  put_u16(out, 4, kRobotProfileSchema);
  put_u16(out, 6, static_cast<std::uint16_t>(kProfileFields));
  put_u32(out, 8, p.given);
  for (std::size_t i = 0; i < kProfileFields; ++i)
    put_u32(out, kProfileBlockFieldsOffset + 4 * i,
            std::bit_cast<std::uint32_t>(profile_value(p, static_cast<ProfileField>(i))));
  put_u32(out, kProfileBlockCrcOffset, crc32_ieee(out.data(), kProfileBlockCrcOffset));
}

/// Reads a block: the magic, the schema version and field count, the CRC, the given bits, then every field
/// against its range, in that order; `out` is written only when the block is valid (kOk).
[[nodiscard]] constexpr ProfileBlockResult decode_profile_block(const ProfileBlock& in,
                                                                RobotProfile<float>& out) {
  using namespace profile_block_detail;
  for (std::size_t i = 0; i < kProfileBlockMagic.size(); ++i)
    if (in[i] != kProfileBlockMagic[i]) return {ProfileBlockStatus::kBadMagic};
  if (get_u16(in, 4) != kRobotProfileSchema || get_u16(in, 6) != kProfileFields)
    return {ProfileBlockStatus::kBadSchemaVersion};
  if (get_u32(in, kProfileBlockCrcOffset) != crc32_ieee(in.data(), kProfileBlockCrcOffset))
    return {ProfileBlockStatus::kBadCrc};
  const std::uint32_t given = get_u32(in, 8);
  if ((given >> kProfileFields) != 0u) return {ProfileBlockStatus::kBadGivenBits};
  RobotProfile<float> p{};
  for (std::size_t i = 0; i < kProfileFields; ++i) {
    const auto f = static_cast<ProfileField>(i);
    const float v = std::bit_cast<float>(get_u32(in, kProfileBlockFieldsOffset + 4 * i));
    if (!in_range(f, static_cast<double>(v))) return {ProfileBlockStatus::kFieldOutOfRange, f};
    profile_value(p, f) = v;
  }
  p.given = given;
  out = p;
  return {ProfileBlockStatus::kOk};
}

}  // namespace diffbot::core

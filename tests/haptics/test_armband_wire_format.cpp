// The armband wire format (plugins/haptic_armband_serial/wire_format.h, motor_packet.hpp) against values
// worked out independently: the CRC-8/SMBUS catalogue check value, and packets whose CRC was computed by
// polynomial long division over GF(2) with 0x107 (not with the bitwise shift register under test).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "motor_packet.hpp"
#include "wire_format.h"

namespace {

using haptel::armband::encode_packet;
using haptel::armband::intensity_to_byte;
using haptel::armband::MotorBytes;
using haptel::armband::PacketBytes;
using haptel::armband::WireFormat;

TEST(ArmbandWireFormat, CrcMatchesTheCatalogueCheckValue) {
  const uint8_t ascii[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(haptel_armband_crc8(ascii, sizeof ascii), 0xF4);
  EXPECT_EQ(HAPTEL_ARMBAND_CRC8_CHECK, 0xF4u);
}

struct Vector {
  std::array<uint8_t, 6> head;
  uint8_t crc;
};

// The test vectors of wire_format.h plus the packets the pty tests expect.
constexpr Vector kVectors[] = {
    {{0xA5, 0x00, 0x00, 0x00, 0x00, 0x00}, 0x5A}, {{0xA5, 0x01, 0xFF, 0x80, 0x40, 0x00}, 0xB9},
    {{0xA5, 0x2A, 0x10, 0x20, 0x30, 0x40}, 0xF9}, {{0xA5, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}, 0xBD},
    {{0xA5, 0x07, 0x00, 0xA5, 0x00, 0xA5}, 0x89}, {{0xA5, 0x00, 0xFF, 0x80, 0x40, 0x00}, 0xDB},
    {{0xA5, 0x00, 0x0A, 0x0D, 0x11, 0x13}, 0x6C}, {{0xA5, 0x01, 0x00, 0x00, 0x00, 0x00}, 0x38},
};

TEST(ArmbandWireFormat, FramedPacketsMatchIndependentlyComputedVectors) {
  for (const auto& v : kVectors) {
    const MotorBytes m{v.head[2], v.head[3], v.head[4], v.head[5]};
    PacketBytes out{};
    ASSERT_EQ(encode_packet(WireFormat::framed, v.head[1], m, out), 7u);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)], v.head[static_cast<std::size_t>(i)]);
    EXPECT_EQ(out[6], v.crc) << "seq " << int(v.head[1]);
    EXPECT_EQ(haptel_armband_framed_valid(out.data()), 1);
  }
}

TEST(ArmbandWireFormat, EverySingleBitErrorIsRejected) {
  PacketBytes good{};
  encode_packet(WireFormat::framed, 0x2A, MotorBytes{0x10, 0x20, 0x30, 0x40}, good);
  for (std::size_t byte = 0; byte < 7; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      PacketBytes bad = good;
      bad[byte] = static_cast<uint8_t>(bad[byte] ^ (1u << bit));
      EXPECT_EQ(haptel_armband_framed_valid(bad.data()), 0) << "byte " << byte << " bit " << bit;
    }
  }
}

TEST(ArmbandWireFormat, PaperPacketIsTheFourMotorBytes) {
  PacketBytes out{};
  ASSERT_EQ(encode_packet(WireFormat::paper, 99, MotorBytes{0xFF, 0x80, 0x40, 0x00}, out), 4u);
  EXPECT_EQ(out[0], 0xFF);
  EXPECT_EQ(out[1], 0x80);
  EXPECT_EQ(out[2], 0x40);
  EXPECT_EQ(out[3], 0x00);
}

TEST(ArmbandWireFormat, IntensityRoundsHalfAwayAndClamps) {
  EXPECT_EQ(intensity_to_byte(0.0), 0);
  EXPECT_EQ(intensity_to_byte(1.0), 255);
  EXPECT_EQ(intensity_to_byte(0.5), 128);    // 127.5 -> 128
  EXPECT_EQ(intensity_to_byte(0.25), 64);    // 63.75 -> 64
  EXPECT_EQ(intensity_to_byte(0.2), 51);     // 51.0
  EXPECT_EQ(intensity_to_byte(0.001), 0);    // 0.255 -> 0
  EXPECT_EQ(intensity_to_byte(0.003), 1);    // 0.765 -> 1
  EXPECT_EQ(intensity_to_byte(0.998), 254);  // 254.49 -> 254
  EXPECT_EQ(intensity_to_byte(0.999), 255);  // 254.745 -> 255
  EXPECT_EQ(intensity_to_byte(-0.3), 0);
  EXPECT_EQ(intensity_to_byte(1.7), 255);
  EXPECT_EQ(intensity_to_byte(std::numeric_limits<double>::infinity()), 255);
  EXPECT_EQ(intensity_to_byte(-std::numeric_limits<double>::infinity()), 0);
  EXPECT_EQ(intensity_to_byte(std::numeric_limits<double>::quiet_NaN()), 0);  // broken input -> off
  for (int k = 0; k <= 255; ++k) EXPECT_EQ(intensity_to_byte(k / 255.0), k);
}

TEST(ArmbandWireFormat, FormatNamesParse) {
  EXPECT_EQ(haptel::armband::parse_wire_format("paper"), WireFormat::paper);
  EXPECT_EQ(haptel::armband::parse_wire_format("framed"), WireFormat::framed);
  EXPECT_FALSE(haptel::armband::parse_wire_format("Framed").has_value());
  EXPECT_FALSE(haptel::armband::parse_wire_format("").has_value());
}

}  // namespace

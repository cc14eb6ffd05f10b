// The SPI frame codec (hal/spidev_frame.md): CRC variant, round trips, clamping, CRC failures,
// and one command frame checked word for word against the layout written out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "hal/spi_frame.hpp"

namespace f = adea::hal::frame;

TEST(SpiFrame, CrcIsCcittFalseWithItsCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(f::crc16_ccitt_false(reinterpret_cast<const std::uint8_t*>(check), 9), 0x29B1);
  // Words are fed high byte first.
  const std::uint16_t words[] = {0x3132, 0x3334};
  const std::uint8_t bytes[] = {0x31, 0x32, 0x33, 0x34};
  EXPECT_EQ(f::crc16_words(words, 2), f::crc16_ccitt_false(bytes, 4));
}

TEST(SpiFrame, CommandMatchesTheDocumentedLayoutWordForWord) {
  f::Command c; // default flags: set_motor | read_ir
  c.left_steps_s = 100;
  c.right_steps_s = -100;
  c.ir_tx = f::FrameGene{3, 0.5f};
  c.ir_tx_sequence = 1;
  const f::Words w = f::encode_command(c);
  const f::Words expected = {
      0x0211,                 // 0: set_motor | read_ir | ir_transmit
      0x0064, 0xFF9C,         // 1-2: left 100, right -100 steps/s
      0x0000, 0x0000, 0x0000, // 3-5: leds, led_cycle, sound
      0x8003, 0x4000, 0x0001, // 6-8: gene valid|index 3, 0.5 in Q15, sequence 1
      0,      0,      0,      0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, // 9-24: reserved
      0xB104,                           // 25: CRC-16/CCITT-FALSE of words 0-24
      0,      0,      0,      0, 0, 0}; // 26-31: padding
  for (std::size_t i = 0; i < f::kTransferWords; ++i) {
    EXPECT_EQ(w[i], expected[i]) << "word " << i;
  }
}

TEST(SpiFrame, MotorSpeedsAreClampedToTheFirmwareLimit) {
  f::Command c;
  c.left_steps_s = 5000;
  c.right_steps_s = -100000;
  const auto d = f::decode_command(f::encode_command(c));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->left_steps_s, 800);
  EXPECT_EQ(d->right_steps_s, -800);
  c.left_steps_s = 800;
  c.right_steps_s = -799;
  const auto e = f::decode_command(f::encode_command(c));
  EXPECT_EQ(e->left_steps_s, 800);
  EXPECT_EQ(e->right_steps_s, -799);
}

TEST(SpiFrame, CommandRoundTrips) {
  f::Command c;
  c.flags = f::kSetMotor | f::kSetLed;
  c.left_steps_s = -321;
  c.right_steps_s = 654;
  c.leds = 0x00FF;
  c.led_cycle = 7;
  c.sound = 2;
  c.ir_tx = f::FrameGene{9, -1.0f};
  c.ir_tx_sequence = 65535;
  const auto d = f::decode_command(f::encode_command(c));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->flags, c.flags | f::kIrTransmit);
  EXPECT_EQ(d->left_steps_s, -321);
  EXPECT_EQ(d->right_steps_s, 654);
  EXPECT_EQ(d->leds, 0x00FF);
  EXPECT_EQ(d->led_cycle, 7);
  EXPECT_EQ(d->sound, 2);
  ASSERT_TRUE(d->ir_tx);
  EXPECT_EQ(d->ir_tx->index, 9);
  EXPECT_FLOAT_EQ(d->ir_tx->value, -1.0f);
  EXPECT_EQ(d->ir_tx_sequence, 65535);

  c.ir_tx.reset(); // no gene: the flag is cleared whatever the caller set
  c.flags |= f::kIrTransmit;
  const auto n = f::decode_command(f::encode_command(c));
  ASSERT_TRUE(n);
  EXPECT_FALSE(n->ir_tx);
  EXPECT_EQ(n->flags & f::kIrTransmit, 0);
}

TEST(SpiFrame, ReplyRoundTrips) {
  f::Reply r;
  for (std::uint16_t i = 0; i < 8; ++i) {
    r.ir[i] = static_cast<std::uint16_t>(4095 - i);
    r.prox_filtered[i] = static_cast<std::uint16_t>(100 + i);
  }
  r.acc = {-1, 2, -3};
  r.mic = {10, 20, 30};
  r.tacho_left = -5;
  r.tacho_right = 6;
  r.battery = 3700;
  r.status = f::kStatusIrBusy;
  r.ir_rx[0] = f::FrameGene{4, 0.25f};
  const auto d = f::decode_reply(f::encode_reply(r));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->ir, r.ir);
  EXPECT_EQ(d->prox_filtered, r.prox_filtered);
  EXPECT_EQ(d->acc, r.acc);
  EXPECT_EQ(d->mic, r.mic);
  EXPECT_EQ(d->tacho_left, -5);
  EXPECT_EQ(d->tacho_right, 6);
  EXPECT_EQ(d->battery, 3700);
  EXPECT_EQ(d->status, f::kStatusIrBusy);
  ASSERT_TRUE(d->ir_rx[0]);
  EXPECT_EQ(d->ir_rx[0]->index, 4);
  EXPECT_NEAR(d->ir_rx[0]->value, 0.25f, 1.0f / 32767);
  EXPECT_FALSE(d->ir_rx[1]);
}

TEST(SpiFrame, AnyFlippedBitFailsTheCrc) {
  f::Reply r;
  r.ir[0] = 1234;
  const f::Words good = f::encode_reply(r);
  for (std::size_t word = 0; word < f::kReplyWords; ++word) {
    for (int bit = 0; bit < 16; bit += 5) {
      f::Words bad = good;
      bad[word] = static_cast<std::uint16_t>(bad[word] ^ (1u << bit));
      EXPECT_FALSE(f::decode_reply(bad)) << "word " << word << " bit " << bit;
    }
  }
  f::Words bad_command = f::encode_command(f::Command{});
  bad_command[1] ^= 1;
  EXPECT_FALSE(f::decode_command(bad_command));
}

TEST(SpiFrame, GeneValuesSaturateInQ15) {
  EXPECT_EQ(f::to_q15(1.0f), 32767);
  EXPECT_EQ(f::to_q15(-1.0f), -32767);
  EXPECT_EQ(f::to_q15(3.0f), 32767);
  EXPECT_EQ(f::to_q15(std::nanf("")), 0);
  EXPECT_FLOAT_EQ(f::from_q15(-32768), -1.0f);
}

#include "hal/spi_frame.hpp"

#include <algorithm>
#include <cmath>

namespace adea::hal::frame {

namespace {

// Word positions; hal/spidev_frame.md is the same table in prose.
namespace cmd {
constexpr std::size_t kFlags = 0, kLeft = 1, kRight = 2, kLeds = 3, kLedCycle = 4, kSound = 5,
                      kTxIndex = 6, kTxValue = 7, kTxSequence = 8, kCrc = 25;
} // namespace cmd
namespace rep {
constexpr std::size_t kIr = 1, kAcc = 9, kMic = 12, kProx = 15, kTachoL = 23, kTachoR = 24,
                      kBattery = 25, kStatus = 26, kRx = 27, kCrc = 31;
} // namespace rep

std::uint16_t u(std::int16_t v) {
  return static_cast<std::uint16_t>(v);
}
std::int16_t s(std::uint16_t v) {
  return static_cast<std::int16_t>(v);
}

std::int16_t clamp_motor(int v) {
  return static_cast<std::int16_t>(std::clamp(v, -kMaxMotorStepsS, kMaxMotorStepsS));
}

std::uint16_t gene_index_word(const std::optional<FrameGene>& g) {
  return g ? static_cast<std::uint16_t>(kGeneValid | g->index) : 0;
}

std::optional<FrameGene> decode_gene(std::uint16_t index_word, std::uint16_t value_word) {
  if ((index_word & kGeneValid) == 0) {
    return std::nullopt;
  }
  return FrameGene{static_cast<std::uint8_t>(index_word & 0xFF), from_q15(s(value_word))};
}

} // namespace

std::uint16_t crc16_ccitt_false(const std::uint8_t* bytes, std::size_t n) {
  std::uint16_t crc = 0xFFFF;
  for (std::size_t i = 0; i < n; ++i) {
    crc = static_cast<std::uint16_t>(crc ^ (bytes[i] << 8));
    for (int b = 0; b < 8; ++b) {
      crc = static_cast<std::uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
    }
  }
  return crc;
}

std::uint16_t crc16_words(const std::uint16_t* words, std::size_t n) {
  // High byte first: the order the words leave the SPI shift register (MSB first), so that the
  // firmware can compute it on the bytes as they arrive.
  std::array<std::uint8_t, 2 * kTransferWords> bytes{};
  for (std::size_t i = 0; i < n; ++i) {
    bytes[2 * i] = static_cast<std::uint8_t>(words[i] >> 8);
    bytes[2 * i + 1] = static_cast<std::uint8_t>(words[i] & 0xFF);
  }
  return crc16_ccitt_false(bytes.data(), 2 * n);
}

std::int16_t to_q15(float v) {
  if (!(v == v)) { // NaN: no gene value, send 0 rather than undefined bits
    return 0;
  }
  return static_cast<std::int16_t>(std::lround(std::clamp(v, -1.0f, 1.0f) * 32767.0f));
}

float from_q15(std::int16_t q) {
  return std::max(-1.0f, static_cast<float>(q) / 32767.0f);
}

Words encode_command(const Command& c) {
  Words w{};
  w[cmd::kFlags] =
      static_cast<std::uint16_t>((c.flags & ~kIrTransmit) | (c.ir_tx ? kIrTransmit : 0));
  w[cmd::kLeft] = u(clamp_motor(c.left_steps_s));
  w[cmd::kRight] = u(clamp_motor(c.right_steps_s));
  w[cmd::kLeds] = c.leds;
  w[cmd::kLedCycle] = c.led_cycle;
  w[cmd::kSound] = c.sound;
  w[cmd::kTxIndex] = gene_index_word(c.ir_tx);
  w[cmd::kTxValue] = c.ir_tx ? u(to_q15(c.ir_tx->value)) : 0;
  w[cmd::kTxSequence] = c.ir_tx_sequence;
  w[cmd::kCrc] = crc16_words(w.data(), cmd::kCrc);
  return w; // words 26..31 stay 0: clocked only because the reply is longer
}

std::optional<Command> decode_command(const Words& w) {
  if (crc16_words(w.data(), cmd::kCrc) != w[cmd::kCrc]) {
    return std::nullopt;
  }
  Command c;
  c.flags = w[cmd::kFlags];
  c.left_steps_s = s(w[cmd::kLeft]);
  c.right_steps_s = s(w[cmd::kRight]);
  c.leds = w[cmd::kLeds];
  c.led_cycle = w[cmd::kLedCycle];
  c.sound = w[cmd::kSound];
  if ((c.flags & kIrTransmit) != 0) {
    c.ir_tx = decode_gene(w[cmd::kTxIndex], w[cmd::kTxValue]);
  }
  c.ir_tx_sequence = w[cmd::kTxSequence];
  return c;
}

Words encode_reply(const Reply& r) {
  Words w{};
  for (std::size_t i = 0; i < 8; ++i) {
    w[rep::kIr + i] = r.ir[i];
    w[rep::kProx + i] = r.prox_filtered[i];
  }
  for (std::size_t i = 0; i < 3; ++i) {
    w[rep::kAcc + i] = u(r.acc[i]);
    w[rep::kMic + i] = u(r.mic[i]);
  }
  w[rep::kTachoL] = u(r.tacho_left);
  w[rep::kTachoR] = u(r.tacho_right);
  w[rep::kBattery] = r.battery;
  w[rep::kStatus] = r.status;
  for (std::size_t g = 0; g < kGenesPerReply; ++g) {
    w[rep::kRx + 2 * g] = gene_index_word(r.ir_rx[g]);
    w[rep::kRx + 2 * g + 1] = r.ir_rx[g] ? u(to_q15(r.ir_rx[g]->value)) : 0;
  }
  w[rep::kCrc] = crc16_words(w.data(), rep::kCrc);
  return w;
}

std::optional<Reply> decode_reply(const Words& w) {
  if (crc16_words(w.data(), rep::kCrc) != w[rep::kCrc]) {
    return std::nullopt;
  }
  Reply r;
  for (std::size_t i = 0; i < 8; ++i) {
    r.ir[i] = w[rep::kIr + i];
    r.prox_filtered[i] = w[rep::kProx + i];
  }
  for (std::size_t i = 0; i < 3; ++i) {
    r.acc[i] = s(w[rep::kAcc + i]);
    r.mic[i] = s(w[rep::kMic + i]);
  }
  r.tacho_left = s(w[rep::kTachoL]);
  r.tacho_right = s(w[rep::kTachoR]);
  r.battery = w[rep::kBattery];
  r.status = w[rep::kStatus];
  for (std::size_t g = 0; g < kGenesPerReply; ++g) {
    r.ir_rx[g] = decode_gene(w[rep::kRx + 2 * g], w[rep::kRx + 2 * g + 1]);
  }
  return r;
}

} // namespace adea::hal::frame

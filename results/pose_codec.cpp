#include "results/pose_codec.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace adea::results {

namespace {

constexpr double kHeadingStepRad = 2.0 * std::numbers::pi / kHeadingSteps;
// A varint of a 64-bit value takes at most 10 bytes: what bounds a block's planes.
constexpr std::size_t kMaxVarintBytes = 10;
// zlib's deflate cannot expand a stream by more than this (its documented limit is 1032:1).
constexpr std::uint64_t kMaxDeflateRatio = 1100;

std::uint64_t zigzag(std::int64_t v) {
  return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
}

std::int64_t unzigzag(std::uint64_t u) {
  return static_cast<std::int64_t>(u >> 1) ^ -static_cast<std::int64_t>(u & 1);
}

void put_varint(std::string& out, std::uint64_t u) {
  while (u >= 0x80) {
    out.push_back(static_cast<char>((u & 0x7f) | 0x80));
    u >>= 7;
  }
  out.push_back(static_cast<char>(u));
}

// Reads one varint at `at`; false if the bytes end first or it runs past 64 bits.
bool get_varint(const std::string& in, std::size_t& at, std::uint64_t& u) {
  u = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (at >= in.size()) {
      return false;
    }
    const auto b = static_cast<std::uint8_t>(in[at++]);
    u |= static_cast<std::uint64_t>(b & 0x7f) << shift;
    if ((b & 0x80) == 0) {
      return true;
    }
  }
  return false;
}

// A heading difference as the shorter way round, in [-kHeadingSteps / 2, kHeadingSteps / 2).
std::int64_t wrap_turn(std::int64_t d) {
  const std::int64_t half = kHeadingSteps / 2;
  return ((d + half) % kHeadingSteps + kHeadingSteps) % kHeadingSteps - half;
}

std::int32_t wrap_heading(std::int64_t h) {
  return static_cast<std::int32_t>((h % kHeadingSteps + kHeadingSteps) % kHeadingSteps);
}

// atan2(y, x) within 1.1e-5 rad (Abramowitz and Stegun, Handbook of Mathematical Functions,
// 4.4.49: atan t on [0, 1] within 1e-5 by an odd polynomial of degree 9), by octants.
double rough_atan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  const double t = std::min(ax, ay) / std::max(ax, ay);
  const double t2 = t * t;
  double a =
      t * (0.9998660 + t2 * (-0.3302995 + t2 * (0.1801410 + t2 * (-0.0851330 + t2 * 0.0208351))));
  a = ay > ax ? std::numbers::pi / 2 - a : a;
  a = x < 0.0 ? std::numbers::pi - a : a;
  return y < 0.0 ? -a : a;
}

// lround(atan2(hy, hx) / kHeadingStepRad), exactly, without atan2 for most headings: the world
// record quantises every body's heading at every tick, and atan2 was most of that. The rough
// angle is within 0.015 steps of the true one, so unless it falls within 0.05 of a half step
// (about 10 % of headings), it rounds to the same step.
std::int64_t heading_step(double hx, double hy) {
  if (hx != 0.0 || hy != 0.0) {
    const double rough = rough_atan2(hy, hx) / kHeadingStepRad;
    const double off_half = std::fabs(rough - std::floor(rough) - 0.5);
    if (off_half > 0.05) {
      return std::lround(rough);
    }
  }
  return std::lround(std::atan2(hy, hx) / kHeadingStepRad);
}

} // namespace

QuantPose quantise_pose(float x, float y, float hx, float hy) {
  QuantPose q;
  q.x = static_cast<std::int32_t>(std::lround(static_cast<double>(x) / kPositionQuantumMm));
  q.y = static_cast<std::int32_t>(std::lround(static_cast<double>(y) / kPositionQuantumMm));
  q.heading = wrap_heading(heading_step(hx, hy));
  return q;
}

double x_mm(const QuantPose& p) {
  return p.x * kPositionQuantumMm;
}

double y_mm(const QuantPose& p) {
  return p.y * kPositionQuantumMm;
}

double heading_rad(const QuantPose& p) {
  const std::int32_t h = p.heading >= kHeadingSteps / 2 ? p.heading - kHeadingSteps : p.heading;
  return h * kHeadingStepRad;
}

void PoseBlockEncoder::put(Plane& plane, std::int64_t value, bool wrap) {
  std::int64_t coded = value;
  if (samples_ >= 1) {
    const std::int64_t delta = wrap ? wrap_turn(value - plane.last) : value - plane.last;
    coded = samples_ == 1 ? delta : delta - plane.last_delta;
    plane.last_delta = delta;
  }
  plane.last = value;
  put_varint(plane.bytes, zigzag(coded));
}

void PoseBlockEncoder::add(const QuantPose& p) {
  put(x_, p.x, false);
  put(y_, p.y, false);
  put(heading_, p.heading, true);
  ++samples_;
}

std::string PoseBlockEncoder::take_planes() {
  std::string out;
  out.reserve(x_.bytes.size() + y_.bytes.size() + heading_.bytes.size());
  out += x_.bytes;
  out += y_.bytes;
  out += heading_.bytes;
  *this = PoseBlockEncoder{};
  return out;
}

namespace {

// One deflate state per thread, reset for each block: a fresh one would allocate and clear its
// buffers (a few hundred KiB) for every block of about 5 KB.
class Deflater {
public:
  Deflater() {
    // Huffman coding alone: the planes are mostly zeros and small varints, which entropy coding
    // packs as well as deflate's match search does (better, here), at a fraction of its time.
    // memLevel 7: a block of up to 8192 symbols, so that a block's planes make one deflate block.
    // The largest window (15 bits, 32 KiB), although no matches are sought: zlib slides its
    // window, and with it its whole hash table (2^(memLevel+7) entries), every window's length of
    // input. With a 512-byte window that slide was 32 hash entries per byte, two thirds of the
    // record's deflate time (callgrind); with 32 KiB a block's planes (a few KB) never slide.
    // Only the stream's header changes with the window (it declares it): the Huffman-coded data
    // is the same.
    rc_ = deflateInit2(&z_, Z_BEST_SPEED, Z_DEFLATED, 15, 7, Z_HUFFMAN_ONLY);
  }
  ~Deflater() {
    if (rc_ == Z_OK) {
      deflateEnd(&z_);
    }
  }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;

  void append(const std::string& in, std::string& out) {
    int rc = rc_ == Z_OK ? deflateReset(&z_) : rc_;
    if (rc != Z_OK) {
      fail(rc);
    }
    const std::size_t head = out.size();
    const uLong bound = deflateBound(&z_, static_cast<uLong>(in.size()));
    out.resize(head + bound);
    z_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
    z_.avail_in = static_cast<uInt>(in.size());
    z_.next_out = reinterpret_cast<Bytef*>(out.data() + head);
    z_.avail_out = static_cast<uInt>(bound);
    rc = deflate(&z_, Z_FINISH);
    if (rc != Z_STREAM_END) {
      fail(rc);
    }
    out.resize(head + z_.total_out);
  }

private:
  [[noreturn]] static void fail(int rc) {
    throw std::runtime_error("pose block: deflate failed (zlib error " + std::to_string(rc) + ")");
  }
  z_stream z_{};
  int rc_ = Z_OK;
};

} // namespace

std::string deflate_planes(const std::string& planes) {
  std::string out;
  put_varint(out, planes.size());
  thread_local Deflater deflater;
  deflater.append(planes, out);
  return out;
}

std::vector<QuantPose> decode_pose_block(const std::string& blob, std::uint32_t samples) {
  std::size_t at = 0;
  std::uint64_t planes_size = 0;
  // Every sample costs at least a byte in each plane, at most kMaxVarintBytes; and deflate
  // expands at most about 1032-fold: so what is allocated is bounded by the BLOB's own size.
  const bool prefixed = get_varint(blob, at, planes_size);
  const std::uint64_t deflated = blob.size() - std::min(blob.size(), at);
  if (!prefixed || planes_size > 3 * kMaxVarintBytes * static_cast<std::uint64_t>(samples) ||
      planes_size < 3 * static_cast<std::uint64_t>(samples) ||
      planes_size > kMaxDeflateRatio * (deflated + 1)) {
    throw PoseDecodeError("pose block: bad length prefix for " + std::to_string(samples) +
                          " samples");
  }
  std::string planes(planes_size, '\0');
  uLongf size = static_cast<uLongf>(planes_size);
  uLong consumed = static_cast<uLong>(blob.size() - at);
  const int rc = uncompress2(reinterpret_cast<Bytef*>(planes.data()), &size,
                             reinterpret_cast<const Bytef*>(blob.data() + at), &consumed);
  // uncompress2 stops at the stream's end: bytes after it are not the block's.
  if (rc != Z_OK || size != planes_size || consumed != blob.size() - at) {
    throw PoseDecodeError("pose block: not a deflate stream of its stated length (zlib " +
                          std::to_string(rc) + ")");
  }
  std::vector<QuantPose> out(samples);
  std::size_t pos = 0;
  for (int plane = 0; plane < 3; ++plane) {
    std::int64_t value = 0, delta = 0;
    for (std::uint32_t i = 0; i < samples; ++i) {
      std::uint64_t u = 0;
      if (!get_varint(planes, pos, u)) {
        throw PoseDecodeError("pose block: truncated after " + std::to_string(i) + " of " +
                              std::to_string(samples) + " samples");
      }
      const std::int64_t coded = unzigzag(u);
      // Modular arithmetic (well defined on garbage too); the range is checked below.
      const auto plus = [](std::int64_t a, std::int64_t b) {
        return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) +
                                         static_cast<std::uint64_t>(b));
      };
      if (i == 0) {
        value = coded;
      } else {
        delta = i == 1 ? coded : plus(delta, coded);
        value = plus(value, delta);
      }
      if (plane == 2) {
        value = wrap_heading(value);
      } else if (value < INT32_MIN || value > INT32_MAX) {
        throw PoseDecodeError("pose block: a position beyond 32 bits");
      }
      QuantPose& p = out[i];
      (plane == 0 ? p.x : plane == 1 ? p.y : p.heading) = static_cast<std::int32_t>(value);
    }
  }
  if (pos != planes.size()) {
    throw PoseDecodeError("pose block: bytes left over after " + std::to_string(samples) +
                          " samples");
  }
  return out;
}

} // namespace adea::results

#include "dcmwalk/common/files.hpp"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace dcmwalk {

void writeFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path + " (cannot create " + tmp + ")");
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  std::error_code ec;
  if (written && flushed && closed) std::filesystem::rename(tmp, path, ec);
  if (!(written && flushed && closed) || ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path);
  }
}

namespace {

/// The first `n` primes.
std::vector<int> primes(int n) {
  std::vector<int> p;
  for (int k = 2; static_cast<int>(p.size()) < n; ++k) {
    bool prime = true;
    for (int q : p) prime = prime && (k % q != 0);
    if (prime) p.push_back(k);
  }
  return p;
}

/// The first 32 bits of the fractional part of x (x > 0, a few units at most).
std::uint32_t frac32(long double x) { return static_cast<std::uint32_t>(std::ldexp(x - std::floor(x), 32)); }

std::uint32_t rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

}  // namespace

std::string sha256Hex(const std::string& data) {
  // FIPS 180-4, sec. 4.2.2 and 5.3.3: K from the cube roots of the first 64 primes, H0 from the square roots of the
  // first 8 (computed, in long double: 64-bit mantissa, cube roots below 7 keep > 60 fractional bits).
  static const auto K = [] {
    std::array<std::uint32_t, 64> k{};
    const auto p = primes(64);
    for (int i = 0; i < 64; ++i) k[i] = frac32(std::cbrt(static_cast<long double>(p[i])));
    return k;
  }();
  std::array<std::uint32_t, 8> H{};
  {
    const auto p = primes(8);
    for (int i = 0; i < 8; ++i) H[i] = frac32(std::sqrt(static_cast<long double>(p[i])));
  }
  // Padding (sec. 5.1.1): a 1 bit, zeros to 448 mod 512 bits, the length in bits as 64-bit big endian.
  std::vector<unsigned char> msg(data.begin(), data.end());
  const std::uint64_t bits = static_cast<std::uint64_t>(data.size()) * 8;
  msg.push_back(0x80);
  while (msg.size() % 64 != 56) msg.push_back(0);
  for (int i = 7; i >= 0; --i) msg.push_back(static_cast<unsigned char>(bits >> (8 * i)));
  std::array<std::uint32_t, 64> w{};
  for (std::size_t off = 0; off < msg.size(); off += 64) {
    for (int t = 0; t < 16; ++t)
      w[t] = (std::uint32_t(msg[off + 4 * t]) << 24) | (std::uint32_t(msg[off + 4 * t + 1]) << 16) |
             (std::uint32_t(msg[off + 4 * t + 2]) << 8) | std::uint32_t(msg[off + 4 * t + 3]);
    for (int t = 16; t < 64; ++t) {
      const std::uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
      const std::uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
      w[t] = w[t - 16] + s0 + w[t - 7] + s1;
    }
    std::uint32_t a = H[0], b = H[1], c = H[2], d = H[3], e = H[4], f = H[5], g = H[6], h = H[7];
    for (int t = 0; t < 64; ++t) {
      const std::uint32_t S1 = rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25);
      const std::uint32_t ch = (e & f) ^ (~e & g);
      const std::uint32_t t1 = h + S1 + ch + K[t] + w[t];
      const std::uint32_t S0 = rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22);
      const std::uint32_t maj = (a & b) ^ (a & c) ^ (b & c);
      const std::uint32_t t2 = S0 + maj;
      h = g, g = f, f = e, e = d + t1, d = c, c = b, b = a, a = t1 + t2;
    }
    H[0] += a, H[1] += b, H[2] += c, H[3] += d, H[4] += e, H[5] += f, H[6] += g, H[7] += h;
  }
  std::string hex;
  char buf[9];
  for (std::uint32_t x : H) {
    std::snprintf(buf, sizeof buf, "%08x", x);
    hex += buf;
  }
  return hex;
}

}  // namespace dcmwalk

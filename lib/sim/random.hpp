#pragma once
// Fast random numbers for the Monte Carlo: xoshiro256++ (Blackman & Vigna 2019) as the bit
// source and Doornik's ZIGNOR ziggurat (2005, 128 blocks) for standard normals. std::mt19937_64
// with std::normal_distribution spent a quarter of a fix's time drawing its 22 normals.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace dss::sim {

// A UniformRandomBitGenerator (usable with the <random> distributions).
class Xoshiro256pp {
 public:
  using result_type = std::uint64_t;
  explicit Xoshiro256pp(std::uint64_t seed = 1) { this->seed(seed); }

  void seed(std::uint64_t seed) {
    // splitmix64 expands the seed, as the generator's authors recommend.
    for (std::uint64_t& s : s_) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      s = z ^ (z >> 31);
    }
  }
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  result_type operator()() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
};

// Standard normal deviates by the ziggurat method (Doornik's ZIGNOR). Stateless once built:
// one shared instance serves every thread (standard_normal()).
class NormalZiggurat {
 public:
  NormalZiggurat();

  double operator()(Xoshiro256pp& rng) const {
    for (;;) {
      const std::uint64_t bits = rng();
      const unsigned i = static_cast<unsigned>(bits & 0x7F);
      const double u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;
      if (std::fabs(u) < r_[i]) return u * x_[i];  // inside the block's rectangle
      if (i == 0) return tail(rng, u < 0.0);
      const double x = u * x_[i];
      const double f0 = std::exp(-0.5 * (x_[i] * x_[i] - x * x));
      const double f1 = std::exp(-0.5 * (x_[i + 1] * x_[i + 1] - x * x));
      if (f1 + rng.uniform() * (f0 - f1) < 1.0) return x;  // inside the wedge
    }
  }

 private:
  static constexpr int kBlocks = 128;
  static constexpr double kR = 3.442619855899;        // start of the tail
  static constexpr double kV = 9.91256303526217e-3;   // area of each block
  double tail(Xoshiro256pp& rng, bool negative) const {
    double x, y;
    do {
      x = std::log(1.0 - rng.uniform()) / kR;
      y = std::log(1.0 - rng.uniform());
    } while (-2.0 * y < x * x);
    return negative ? x - kR : kR - x;
  }
  std::array<double, kBlocks + 1> x_{};
  std::array<double, kBlocks> r_{};
};

inline NormalZiggurat::NormalZiggurat() {
  double f = std::exp(-0.5 * kR * kR);
  x_[0] = kV / f;  // the bottom block: rectangle plus tail
  x_[1] = kR;
  x_[kBlocks] = 0.0;
  for (int i = 2; i < kBlocks; ++i) {
    x_[i] = std::sqrt(-2.0 * std::log(kV / x_[i - 1] + f));
    f = std::exp(-0.5 * x_[i] * x_[i]);
  }
  for (int i = 0; i < kBlocks; ++i) r_[i] = x_[i + 1] / x_[i];
}

inline const NormalZiggurat& standard_normal() {
  static const NormalZiggurat kNormal;
  return kNormal;
}

}  // namespace dss::sim

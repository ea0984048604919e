#pragma once
// A tiny deterministic generator for the seeded maps and scenarios:
// std::uniform_real_distribution is not specified bit-for-bit across
// standard libraries, this is.

#include <cstdint>
#include <random>

namespace coopmmr::scenario {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double Uniform(double lo, double hi) {
    const double u = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  }
  int Int(int lo, int hi) { return lo + static_cast<int>(engine_() % static_cast<std::uint64_t>(hi - lo + 1)); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace coopmmr::scenario

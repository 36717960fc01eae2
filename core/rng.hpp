#pragma once
// Random streams. Every draw comes from a generator seeded by derive_seed(master, run, stream):
// never from a global generator, std::random_device, thread identity or time. The uniform and
// normal transforms are ours (not std::*_distribution, whose algorithms are unspecified), so a
// seed gives the same numbers with any standard library.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace gaintune {

/// One step of splitmix64 (Steele, Lea, Flood 2014): advances `state`, returns a mixed word.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Purposes of the streams of one run; new purposes get new numbers, never reuse one.
enum class Stream : std::uint64_t {
  // (2, 4 and 5 were reserved for NLopt, restarts and refinement, which draw from the
  // optimizer stream; the values of the others never change: they seed recorded results.)
  optimizer = 1,    // the algorithm's own draws
  problem = 3,      // problem instances (e.g. a seeded shift)
  scenario = 6,     // sampled closed-loop scenarios (PVTOL's Monte-Carlo set; run = draw index)
};

/// Seed of stream `stream` of run `run` under `master`: a function of the three numbers only.
inline std::uint64_t derive_seed(std::uint64_t master, std::uint64_t run, std::uint64_t stream) {
  std::uint64_t s = master;
  std::uint64_t a = splitmix64(s);
  s = a ^ (run * 0xD1B54A32D192ED03ull);
  std::uint64_t b = splitmix64(s);
  s = b ^ (stream * 0x8CB92BA72F3D8DD7ull);
  return splitmix64(s);
}
inline std::uint64_t derive_seed(std::uint64_t master, std::uint64_t run, Stream stream) {
  return derive_seed(master, run, static_cast<std::uint64_t>(stream));
}

/// The generator of one run and purpose (mt19937_64 with portable transforms).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed), seed_(seed) {}
  std::uint64_t seed() const { return seed_; }
  std::uint64_t next() { return gen_(); }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi] (clamped: lo + (hi - lo) u may round past hi).
  double uniform(double lo, double hi) {
    const double v = lo + (hi - lo) * uniform();
    return v > hi ? hi : v;
  }
  /// Standard normal by Box-Muller; both values of a pair are used, in order.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1;
    do u1 = uniform();
    while (u1 <= 0.0);
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }
  /// Uniform integer in [0, n) (rejection sampling; no modulo bias).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t v;
    do v = gen_();
    while (v >= limit);
    return v % n;
  }
  /// Fisher–Yates shuffle of `items` in place (from the back, one below() per position).
  template <class T>
  void shuffle(std::vector<T>& items) {
    for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[below(i)]);
  }

 private:
  std::mt19937_64 gen_;
  std::uint64_t seed_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace gaintune

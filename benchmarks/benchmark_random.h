#ifndef meltdem_benchmarks_benchmark_random_h
#define meltdem_benchmarks_benchmark_random_h

// A random sequence the benchmark programs share so that their scenes are
// the same on every rank, platform and library version.

#include <cstdint>

namespace MeltDEM::Benchmarks
{
  /// Uniform numbers in [0, 1) from a 64-bit linear congruential generator
  /// (Knuth's MMIX constants).
  struct Random
  {
    std::uint64_t state;

    double
    operator()()
    {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return (state >> 11) * (1.0 / 9007199254740992.0);
    }
  };
} // namespace MeltDEM::Benchmarks

#endif

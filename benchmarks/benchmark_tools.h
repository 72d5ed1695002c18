#ifndef meltdem_benchmarks_benchmark_tools_h
#define meltdem_benchmarks_benchmark_tools_h

// Small helpers the benchmark programs share: a random sequence that makes
// their scenes the same on every rank, platform and library version, and
// the median of repeated measurements.

#include <algorithm>
#include <cstdint>
#include <vector>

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

  /// The median of @p v (the upper one of an even count).
  template <typename T>
  T
  median(std::vector<T> v)
  {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }
} // namespace MeltDEM::Benchmarks

#endif

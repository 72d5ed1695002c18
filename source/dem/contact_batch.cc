#include <meltdem/dem/contact_batch.h>

namespace MeltDEM::DEM
{
  namespace generic
  {
    template <int dim, bool tangential, RollingResistanceModel rolling>
    void
    evaluate_pair_batch(const PairBatchInput<dim> &,
                        const unsigned int *,
                        const unsigned int,
                        PairBatchLoads<dim> &);
  }
  namespace avx2
  {
    template <int dim, bool tangential, RollingResistanceModel rolling>
    void
    evaluate_pair_batch(const PairBatchInput<dim> &,
                        const unsigned int *,
                        const unsigned int,
                        PairBatchLoads<dim> &);
  }

  namespace
  {
    bool
    cpu_has_avx2()
    {
#if defined(__x86_64__) && defined(__GNUC__)
      static const bool has =
        __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
      return has;
#else
      return false;
#endif
    }
  } // namespace



  template <int dim, bool tangential, RollingResistanceModel rolling>
  void
  evaluate_pair_batch(const PairBatchInput<dim> &input,
                      const unsigned int        *entries,
                      const unsigned int         count,
                      PairBatchLoads<dim>       &loads)
  {
    if (cpu_has_avx2())
      avx2::evaluate_pair_batch<dim, tangential, rolling>(input,
                                                          entries,
                                                          count,
                                                          loads);
    else
      generic::evaluate_pair_batch<dim, tangential, rolling>(input,
                                                             entries,
                                                             count,
                                                             loads);
  }



  const char *
  pair_batch_instruction_set()
  {
    return cpu_has_avx2() ? "AVX2+FMA" : "SSE2";
  }



#define MELTDEM_INSTANTIATE(dim, tangential, rolling)          \
  template void evaluate_pair_batch<dim, tangential, rolling>( \
    const PairBatchInput<dim> &,                               \
    const unsigned int *,                                      \
    const unsigned int,                                        \
    PairBatchLoads<dim> &);
  MELTDEM_FOR_EACH_PAIR_BATCH(MELTDEM_INSTANTIATE, 2)
  MELTDEM_FOR_EACH_PAIR_BATCH(MELTDEM_INSTANTIATE, 3)
} // namespace MeltDEM::DEM

#ifndef meltdem_core_mpi_utilities_h
#define meltdem_core_mpi_utilities_h

#include <vector>

#include <mpi.h>

namespace MeltDEM
{
  /// Sum @p values over the ranks of @p comm, in place (collective).
  inline void
  sum_over_ranks(std::vector<double> &values, const MPI_Comm comm)
  {
    MPI_Allreduce(MPI_IN_PLACE,
                  values.data(),
                  static_cast<int>(values.size()),
                  MPI_DOUBLE,
                  MPI_SUM,
                  comm);
  }
} // namespace MeltDEM

#endif

#ifndef meltdem_core_mpi_utilities_h
#define meltdem_core_mpi_utilities_h

#include <cstddef>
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
  /**
   * Send byte buffers to other ranks (send[r] to rank r, send[self] ignored)
   * and return what every rank sent here (received[r] from rank r).
   * Collective. Any size: the buffers go in rounds of at most
   * @p round_bytes per pair of ranks (0: the largest size whose counts and
   * displacements fit MPI's int), as many rounds as the longest needs.
   */
  std::vector<std::vector<char>>
  exchange_buffers(const MPI_Comm                        comm,
                   const std::vector<std::vector<char>> &send,
                   const std::size_t                     round_bytes = 0);
} // namespace MeltDEM

#endif

#include <meltdem/core/mpi_utilities.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

namespace MeltDEM
{
  using namespace dealii;

  std::vector<std::vector<char>>
  exchange_buffers(const MPI_Comm                        comm,
                   const std::vector<std::vector<char>> &send,
                   const std::size_t                     round_bytes)
  {
    const unsigned int size = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    std::vector<std::vector<char>> received(size);
    if (size == 1)
      return received;
    // per round and pair at most 'chunk' bytes: a round's displacements
    // (up to size * chunk) fit an int
    const std::size_t chunk =
      round_bytes > 0 ?
        std::min<std::size_t>(round_bytes,
                              std::numeric_limits<int>::max() / size) :
        std::numeric_limits<int>::max() / size;
    std::uint64_t rounds = 0;
    for (unsigned int r = 0; r < size; ++r)
      if (r != rank)
        rounds =
          std::max<std::uint64_t>(rounds, (send[r].size() + chunk - 1) / chunk);
    MPI_Allreduce(MPI_IN_PLACE, &rounds, 1, MPI_UINT64_T, MPI_MAX, comm);

    std::vector<int> send_counts(size), receive_counts(size),
      send_displs(size + 1, 0), receive_displs(size + 1, 0);
    std::vector<char> send_buffer, receive_buffer;
    for (std::uint64_t round = 0; round < rounds; ++round)
      {
        const std::size_t begin = round * chunk;
        for (unsigned int r = 0; r < size; ++r)
          {
            send_counts[r] =
              r == rank || send[r].size() <= begin ?
                0 :
                static_cast<int>(std::min(chunk, send[r].size() - begin));
            send_displs[r + 1] = send_displs[r] + send_counts[r];
          }
        MPI_Alltoall(send_counts.data(),
                     1,
                     MPI_INT,
                     receive_counts.data(),
                     1,
                     MPI_INT,
                     comm);
        for (unsigned int r = 0; r < size; ++r)
          receive_displs[r + 1] = receive_displs[r] + receive_counts[r];
        send_buffer.resize(send_displs[size]);
        receive_buffer.resize(receive_displs[size]);
        for (unsigned int r = 0; r < size; ++r)
          if (send_counts[r] > 0)
            std::memcpy(send_buffer.data() + send_displs[r],
                        send[r].data() + begin,
                        send_counts[r]);
        MPI_Alltoallv(send_buffer.data(),
                      send_counts.data(),
                      send_displs.data(),
                      MPI_CHAR,
                      receive_buffer.data(),
                      receive_counts.data(),
                      receive_displs.data(),
                      MPI_CHAR,
                      comm);
        for (unsigned int r = 0; r < size; ++r)
          received[r].insert(received[r].end(),
                             receive_buffer.begin() + receive_displs[r],
                             receive_buffer.begin() + receive_displs[r + 1]);
      }
    return received;
  }
} // namespace MeltDEM

// exchange_buffers() in rounds: with at most 1000 bytes per pair of ranks
// and round, every rank sends each other rank 10007 (r + 1) + 3 d bytes
// (r the sender, d the receiver), so the ranks need different numbers of
// rounds (11 and 21 on 2 ranks) and the last chunk of each buffer is
// partial. Every byte must arrive in order: byte k from rank r is
// (31 r + 7 k) mod 251. Rank 0 writes, per rank, the bytes received
// from each sender and whether they all match (exact: numdiff -a 0 -r 0).
// numdiff: -a 0 -r 0
#include <meltdem/dem/particle_exchange.h>

#include <deal.II/base/mpi.h>

#include <fstream>
#include <sstream>

using namespace MeltDEM::DEM;

namespace
{
  char
  pattern(const unsigned int sender, const std::size_t k)
  {
    return static_cast<char>((31 * sender + 7 * k) % 251);
  }

  std::size_t
  length(const unsigned int sender, const unsigned int receiver)
  {
    return 10007 * (sender + 1) + 3 * receiver;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                           comm = MPI_COMM_WORLD;
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
  const unsigned int size = dealii::Utilities::MPI::n_mpi_processes(comm);

  std::vector<std::vector<char>> send(size);
  for (unsigned int d = 0; d < size; ++d)
    if (d != rank)
      for (std::size_t k = 0; k < length(rank, d); ++k)
        send[d].push_back(pattern(rank, k));
  const auto received = MeltDEM::exchange_buffers(comm, send, 1000);

  std::ostringstream report;
  for (unsigned int s = 0; s < size; ++s)
    {
      const std::size_t expected = s == rank ? 0 : length(s, rank);
      bool              match    = received[s].size() == expected;
      for (std::size_t k = 0; match && k < expected; ++k)
        match = received[s][k] == pattern(s, k);
      report << "rank " << rank << " from " << s << ": " << received[s].size()
             << " bytes of " << expected << ", "
             << (match ? "all in order" : "WRONG") << "\n";
    }
  const auto reports = dealii::Utilities::MPI::gather(comm, report.str(), 0);
  if (rank == 0)
    {
      std::ofstream out("output");
      for (const auto &r : reports)
        out << r;
    }
}

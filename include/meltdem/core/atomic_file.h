#ifndef meltdem_core_atomic_file_h
#define meltdem_core_atomic_file_h

#include <functional>
#include <ostream>
#include <string>

#include <mpi.h>

namespace MeltDEM
{
  /**
   * Write a file so that readers (and a crash) only ever see the old or the
   * complete new version: @p writer fills "<path>.tmp", which is flushed and
   * then renamed onto @p path. Throws std::runtime_error naming the file if
   * it cannot be written.
   */
  void
  write_file_atomically(const std::string                         &path,
                        const std::function<void(std::ostream &)> &writer,
                        const bool binary = false);

  /// Create @p directory and its parents if they do not exist.
  void
  create_directories(const std::string &directory);

  /**
   * Make sure @p directory exists and can be written, before a run writes
   * anything into it; collective on @p comm. Rank 0 creates it and writes
   * and removes a probe file; if that fails, every rank throws the same
   * InputError naming @p parameter (the parameter that gave the directory),
   * so that the run stops with one message instead of one rank alone.
   */
  void
  prepare_output_directory(const std::string &directory,
                           const std::string &parameter,
                           const MPI_Comm     comm);
} // namespace MeltDEM

#endif

#ifndef meltdem_core_atomic_file_h
#define meltdem_core_atomic_file_h

#include <functional>
#include <ostream>
#include <string>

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
} // namespace MeltDEM

#endif

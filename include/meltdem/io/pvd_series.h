#ifndef meltdem_io_pvd_series_h
#define meltdem_io_pvd_series_h

#include <string>
#include <utility>
#include <vector>

namespace MeltDEM::IO
{
  /**
   * A ParaView collection (.pvd) of frames (time, file), rewritten
   * atomically after each new frame; a restarted run takes over the frames
   * up to its restart time (resume()), so that later ones are neither
   * repeated nor renumbered.
   */
  class PVDSeries
  {
  public:
    /// @p path: the .pvd file.
    explicit PVDSeries(const std::string &path = "");

    /// Keep the frames of the existing file up to @p time (a restart).
    void
    resume(const double time);

    /// Add a frame (on every rank: the frames number the files).
    void
    add(const double time, const std::string &file);

    /// Rewrite the file, atomically (one rank).
    void
    write() const;

    /// Number of frames: the index of the next one.
    unsigned int
    size() const
    {
      return frames.size();
    }

    const std::vector<std::pair<double, std::string>> &
    entries() const
    {
      return frames;
    }

  private:
    std::string                                 path;
    std::vector<std::pair<double, std::string>> frames;
  };

  /// Write a ParaView collection file listing (time, file) pairs, atomically.
  void
  write_pvd(const std::string                                 &path,
            const std::vector<std::pair<double, std::string>> &frames);
} // namespace MeltDEM::IO

#endif

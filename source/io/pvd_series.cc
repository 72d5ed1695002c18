#include <meltdem/core/atomic_file.h>
#include <meltdem/io/pvd_series.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace MeltDEM::IO
{
  PVDSeries::PVDSeries(const std::string &path)
    : path(path)
  {
  }



  void
  PVDSeries::resume(const double time)
  {
    frames.clear();
    // the restart time as the file prints it (%.10g)
    char printed[64];
    std::snprintf(printed, sizeof(printed), "%.10g", time);
    const double  last = std::atof(printed);
    std::ifstream in(path);
    std::string   line;
    while (std::getline(in, line))
      {
        const auto t = line.find("timestep=\""), f = line.find("file=\"");
        if (t == std::string::npos || f == std::string::npos)
          continue;
        const double      frame_time = std::atof(line.c_str() + t + 10);
        const auto        end        = line.find('"', f + 6);
        const std::string file       = line.substr(f + 6, end - f - 6);
        if (frame_time <= last)
          frames.emplace_back(frame_time, file);
      }
  }



  void
  PVDSeries::add(const double time, const std::string &file)
  {
    frames.emplace_back(time, file);
  }



  void
  PVDSeries::write() const
  {
    write_pvd(path, frames);
  }



  void
  write_pvd(const std::string                                 &path,
            const std::vector<std::pair<double, std::string>> &frames)
  {
    write_file_atomically(path, [&](std::ostream &out) {
      out
        << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
           "byte_order=\"LittleEndian\">\n  <Collection>\n";
      char buffer[64];
      for (const auto &[time, file] : frames)
        {
          std::snprintf(buffer, sizeof(buffer), "%.10g", time);
          out << "    <DataSet timestep=\"" << buffer
              << "\" group=\"\" part=\"0\" file=\"" << file << "\"/>\n";
        }
      out << "  </Collection>\n</VTKFile>\n";
    });
  }
} // namespace MeltDEM::IO

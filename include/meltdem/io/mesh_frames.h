#ifndef meltdem_io_mesh_frames_h
#define meltdem_io_mesh_frames_h

#include <meltdem/io/pvd_series.h>

#include <deal.II/numerics/data_out.h>

#include <string>

#include <mpi.h>

namespace MeltDEM::IO
{
  using namespace dealii;

  /**
   * Frames of fields on a distributed mesh: each write() puts one VTU piece
   * per rank and a PVTU record that joins them into the directory (base
   * name, frame number), and rewrites the PVD series (atomically, rank 0).
   * A restarted run resumes the series at its restart time.
   */
  template <int dim>
  class MeshFrames
  {
  public:
    MeshFrames(const std::string &directory,
               const std::string &base_name,
               const MPI_Comm     comm);

    /// Continue the series of an interrupted run at @p time.
    void
    resume(const double time);

    /// Write the patches of @p out as the frame at @p time (collective).
    void
    write(const DataOut<dim> &out, const double time);

  private:
    std::string directory, base_name;
    MPI_Comm    comm;
    PVDSeries   series;
  };
} // namespace MeltDEM::IO

#endif

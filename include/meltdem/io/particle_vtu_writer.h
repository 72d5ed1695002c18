#ifndef meltdem_io_particle_vtu_writer_h
#define meltdem_io_particle_vtu_writer_h

#include <meltdem/core/tensor_utilities.h>
#include <meltdem/io/pvd_series.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <mpi.h>

namespace MeltDEM::IO
{
  /**
   * The point data of n particles as the VTU writer reads them: arrays of
   * length n owned by the caller (a DEM particle store's owned particles).
   */
  template <int dim>
  struct ParticleFields
  {
    unsigned int              n = 0;
    const std::uint64_t      *id;
    const Point<dim>         *position;
    const double             *radius;
    const std::uint32_t      *material;
    const Tensor<1, dim>     *velocity;
    const AngularVector<dim> *angular_velocity;
    const Tensor<1, dim>     *force;
    const AngularVector<dim> *torque;
  };

  /**
   * Writes the owned particles as a VTK unstructured grid of vertices (.vtu,
   * base64 binary) with the point data id, radius, material, velocity,
   * angular velocity, force, torque and number of contacts, and keeps a
   * ParaView .pvd series of all files written. With several ranks each rank
   * writes its piece and rank 0 a .pvtu that joins them. Every file is
   * written atomically (see write_file_atomically()).
   */
  template <int dim>
  class ParticleVTUWriter
  {
  public:
    /// Files go to "<directory>/<base_name>_NNNNN.vtu" and "<base_name>.pvd".
    ParticleVTUWriter(const std::string &directory,
                      const std::string &base_name,
                      const MPI_Comm     comm = MPI_COMM_SELF);

    /// Restart at @p time: take over the frames of the existing .pvd file
    /// up to that time (later ones are dropped).
    void
    resume(const double time);

    /// Write one frame at @p time and update the .pvd file (collective).

    void
    write(const ParticleFields<dim>       &particles,
          const std::vector<unsigned int> &contacts_per_particle,
          const double                     time);

  private:
    std::string directory;
    std::string base_name;
    MPI_Comm    comm;
    PVDSeries   series;
  };

} // namespace MeltDEM::IO

#endif

#include <meltdem/io/mesh_frames.h>

namespace MeltDEM::IO
{
  template <int dim>
  MeshFrames<dim>::MeshFrames(const std::string &directory,
                              const std::string &base_name,
                              const MPI_Comm     comm)
    : directory(directory)
    , base_name(base_name)
    , comm(comm)
    , series(directory + "/" + base_name + ".pvd")
  {
  }



  template <int dim>
  void
  MeshFrames<dim>::resume(const double time)
  {
    series.resume(time);
  }



  template <int dim>
  void
  MeshFrames<dim>::write(const DataOut<dim> &out, const double time)
  {
    const std::string record = out.write_vtu_with_pvtu_record(directory + "/",
                                                              base_name,
                                                              series.size(),
                                                              comm,
                                                              4);
    series.add(time, record);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      series.write();
  }



  template class MeshFrames<2>;
  template class MeshFrames<3>;
} // namespace MeltDEM::IO

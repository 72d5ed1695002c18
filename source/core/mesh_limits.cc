#include <meltdem/core/exceptions.h>
#include <meltdem/core/mesh_limits.h>

#include <deal.II/base/mpi.h>

#include <unistd.h>

namespace MeltDEM
{
  double
  physical_memory(const MPI_Comm comm)
  {
    MPI_Comm node;
    MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
    int ranks_on_node = 1;
    MPI_Comm_size(node, &ranks_on_node);
    MPI_Comm_free(&node);
    const double bytes = static_cast<double>(sysconf(_SC_PHYS_PAGES)) *
                         static_cast<double>(sysconf(_SC_PAGE_SIZE));
    return dealii::Utilities::MPI::sum(bytes / ranks_on_node, comm);
  }



  void
  check_mesh_memory(const double       n_cells,
                    const int          dim,
                    const std::string &where,
                    const MPI_Comm     comm)
  {
    const double per_cell =
      dim == 2 ? min_bytes_per_cell_2d : min_bytes_per_cell_3d;
    const double needed    = n_cells * per_cell;
    const double available = physical_memory(comm);
    check_input(needed <= available,
                where,
                "the mesh would have " + to_string(n_cells) +
                  " cells, needing at least " + to_string(needed / 1e9) +
                  " GB (" + to_string(per_cell) +
                  " bytes per cell), more "
                  "than the " +
                  to_string(available / 1e9) +
                  " GB of memory of the machines this run is on",
                "fewer refinements or subdivisions, or more machines");
  }



  template <int dim>
  void
  check_flagged_mesh_memory(
    const dealii::parallel::distributed::Triangulation<dim> &mesh,
    const std::string                                       &where)
  {
    double flagged = 0;
    for (const auto &cell : mesh.active_cell_iterators())
      if (cell->is_locally_owned() && cell->refine_flag_set())
        flagged += 1;
    const MPI_Comm comm = mesh.get_communicator();
    check_mesh_memory(mesh.n_global_active_cells() +
                        ((1 << dim) - 1) *
                          dealii::Utilities::MPI::sum(flagged, comm),
                      dim,
                      where,
                      comm);
  }



  template void
  check_flagged_mesh_memory<2>(
    const dealii::parallel::distributed::Triangulation<2> &,
    const std::string &);
  template void
  check_flagged_mesh_memory<3>(
    const dealii::parallel::distributed::Triangulation<3> &,
    const std::string &);
} // namespace MeltDEM

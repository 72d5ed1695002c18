#include <meltdem/core/mesh_flags.h>

#include <deal.II/base/mpi.h>

namespace MeltDEM
{
  template <int dim>
  bool
  flags_change_mesh(dealii::parallel::distributed::Triangulation<dim> &mesh)
  {
    mesh.prepare_coarsening_and_refinement();
    bool flagged = false;
    for (const auto &cell : mesh.active_cell_iterators())
      if (cell->is_locally_owned() &&
          (cell->refine_flag_set() || cell->coarsen_flag_set()))
        {
          flagged = true;
          break;
        }
    return dealii::Utilities::MPI::logical_or(flagged, mesh.get_communicator());
  }



  template bool
  flags_change_mesh<2>(dealii::parallel::distributed::Triangulation<2> &);
  template bool
  flags_change_mesh<3>(dealii::parallel::distributed::Triangulation<3> &);
} // namespace MeltDEM

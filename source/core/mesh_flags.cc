#include <meltdem/core/mesh_flags.h>
#include <meltdem/core/mesh_limits.h>

#include <deal.II/base/mpi.h>

namespace MeltDEM
{
  template <int dim>
  bool
  flags_change_mesh(dealii::parallel::distributed::Triangulation<dim> &mesh,
                    const std::string                                 &where)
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
    if (!dealii::Utilities::MPI::logical_or(flagged, mesh.get_communicator()))
      return false;
    check_flagged_mesh_memory(mesh, where);
    return true;
  }



  template bool
  flags_change_mesh<2>(dealii::parallel::distributed::Triangulation<2> &,
                       const std::string &);
  template bool
  flags_change_mesh<3>(dealii::parallel::distributed::Triangulation<3> &,
                       const std::string &);
} // namespace MeltDEM

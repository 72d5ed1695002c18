#include "flow_mesh_transfer.h"

#include <deal.II/dofs/dof_tools.h>

namespace MeltDEM::Flow
{
  template <int dim>
  void
  FlowMeshTransfer<dim>::prepare(
    const std::vector<const DoFHandler<dim> *>           &dofs,
    const std::vector<const DistributedVector<double> *> &vectors)
  {
    AssertThrow(dofs.size() == vectors.size(), ExcInternalError());
    kept.clear();
    kept.resize(vectors.size());
    for (unsigned int k = 0; k < kept.size(); ++k)
      {
        // every locally relevant DoF ghosted
        IndexSet relevant;
        DoFTools::extract_locally_relevant_dofs(*dofs[k], relevant);
        kept[k].values.reinit(dofs[k]->locally_owned_dofs(),
                              relevant,
                              dofs[k]->get_triangulation().get_communicator());
        kept[k].values.copy_locally_owned_data_from(*vectors[k]);
        kept[k].values.update_ghost_values();
        kept[k].transfer = std::make_unique<Transfer>(*dofs[k]);
        kept[k].transfer->prepare_for_coarsening_and_refinement(kept[k].values);
      }
  }



  template <int dim>
  void
  FlowMeshTransfer<dim>::interpolate(const unsigned int               k,
                                     const DoFHandler<dim>           &dof,
                                     const AffineConstraints<double> &c,
                                     DistributedVector<double>       &dst)
  {
    AssertThrow(k < kept.size(),
                ExcMessage(
                  "FlowMeshTransfer::interpolate() without prepare()"));
    // interpolate() writes the ghost DoFs of owned cells too: the target
    // needs every locally relevant DoF; hanging nodes (and periodic
    // partners) then follow from the transferred values
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(dof, relevant);
    DistributedVector<double> out(dof.locally_owned_dofs(),
                                  relevant,
                                  dof.get_triangulation().get_communicator());
    kept[k].transfer->interpolate(out);
    dst.copy_locally_owned_data_from(out);
    c.distribute(dst);
  }



  template class FlowMeshTransfer<2>;
  template class FlowMeshTransfer<3>;
} // namespace MeltDEM::Flow

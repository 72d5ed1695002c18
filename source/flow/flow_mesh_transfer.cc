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
    keep(dofs, vectors);
    for (auto &field : kept)
      field.transfer->prepare_for_coarsening_and_refinement(field.values);
  }



  template <int dim>
  void
  FlowMeshTransfer<dim>::keep(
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



  template <int dim>
  void
  FlowMeshTransfer<dim>::prepare_serialization(
    const std::vector<const DoFHandler<dim> *>           &dofs,
    const std::vector<const DistributedVector<double> *> &vectors)
  {
    keep(dofs, vectors);
    for (auto &field : kept)
      field.transfer->prepare_for_serialization(field.values);
  }



  template <int dim>
  void
  FlowMeshTransfer<dim>::deserialize(
    const std::vector<const DoFHandler<dim> *>     &dofs,
    const std::vector<DistributedVector<double> *> &targets)
  {
    AssertThrow(dofs.size() == targets.size(), ExcInternalError());
    for (unsigned int k = 0; k < targets.size(); ++k)
      {
        // the cells write the DoFs they touch, ghosts included: the target
        // holds every locally relevant DoF
        Transfer transfer(*dofs[k]);
        IndexSet relevant;
        DoFTools::extract_locally_relevant_dofs(*dofs[k], relevant);
        DistributedVector<double> owned(
          dofs[k]->locally_owned_dofs(),
          relevant,
          dofs[k]->get_triangulation().get_communicator());
        transfer.deserialize(owned);
        // the saved values of every DoF, constrained ones included: the
        // state bit for bit
        targets[k]->copy_locally_owned_data_from(owned);
      }
  }



  template class FlowMeshTransfer<2>;
  template class FlowMeshTransfer<3>;
} // namespace MeltDEM::Flow

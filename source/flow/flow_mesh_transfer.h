#ifndef meltdem_flow_flow_mesh_transfer_h
#define meltdem_flow_flow_mesh_transfer_h

#include <deal.II/distributed/solution_transfer.h>

#include <memory>
#include <vector>

#include "flow_discretization.h"

namespace MeltDEM::Flow
{
  /**
   * Carries finite element fields over a change of the mesh (refinement,
   * coarsening): prepare() before Triangulation::
   * execute_coarsening_and_refinement(), interpolate() after the new DoFs are
   * distributed. One SolutionTransfer per field (measured with deal.II 9.4:
   * one transfer of two vectors at once returned wrong values on two ranks
   * after refinement). Exact under refinement.
   */
  template <int dim>
  class FlowMeshTransfer
  {
  public:
    /// Keep @p vectors, each a field of @p dofs[k] (any layout).
    void
    prepare(const std::vector<const DoFHandler<dim> *>           &dofs,
            const std::vector<const DistributedVector<double> *> &vectors);

    /// Whether prepare() holds fields not yet interpolated.
    bool
    pending() const
    {
      return !kept.empty();
    }

    unsigned int
    n_fields() const
    {
      return kept.size();
    }

    /// Field @p k on the new mesh into @p dst (owned values; its constraints
    /// @p c distributed), for @p dof the field's DoFHandler, redistributed.
    void
    interpolate(const unsigned int               k,
                const DoFHandler<dim>           &dof,
                const AffineConstraints<double> &c,
                DistributedVector<double>       &dst);

    /// Checkpoints: attach @p vectors (fields of @p dofs) to the mesh for
    /// the next Triangulation::save().
    void
    prepare_serialization(
      const std::vector<const DoFHandler<dim> *>           &dofs,
      const std::vector<const DistributedVector<double> *> &vectors);

    /**
     * After Triangulation::load() and the DoFs distributed anew: read the
     * fields of prepare_serialization(), in its order, into @p targets (any
     * layout with the owned DoFs; ghosts not updated).
     */
    static void
    deserialize(const std::vector<const DoFHandler<dim> *>     &dofs,
                const std::vector<DistributedVector<double> *> &targets);

    /// Forget the fields (after the last interpolate()).
    void
    clear()
    {
      kept.clear();
    }

  private:
    /// The fields ghosted, with a transfer each (not yet registered).
    void
    keep(const std::vector<const DoFHandler<dim> *>           &dofs,
         const std::vector<const DistributedVector<double> *> &vectors);

    using Transfer =
      parallel::distributed::SolutionTransfer<dim, DistributedVector<double>>;
    struct KeptField
    {
      DistributedVector<double> values;
      std::unique_ptr<Transfer> transfer;
    };
    std::vector<KeptField> kept;
  };
} // namespace MeltDEM::Flow

#endif

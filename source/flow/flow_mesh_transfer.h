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

    /// Forget the fields (after the last interpolate()).
    void
    clear()
    {
      kept.clear();
    }

  private:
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

#ifndef meltdem_flow_load_integrator_h
#define meltdem_flow_load_integrator_h

#include <meltdem/flow/hydrodynamic_loads.h>

#include <deal.II/base/function.h>

#include "cell_coefficients.h"
#include "flow_discretization.h"

namespace MeltDEM::Flow
{
  /**
   * Integrates the partial hydrodynamic loads (see PartialLoad) of the
   * obstacles over this rank's cells for a flow state, with the coefficients
   * (density, field force) the state was solved with. No communication.
   */
  template <int dim, int degree>
  class LoadIntegrator
  {
  public:
    LoadIntegrator(const FlowDiscretization<dim, degree> &discretization,
                   const CellCoefficients<dim, double>   &coefficients,
                   const ObstacleSet<dim>                &obstacles,
                   const double                           penalty,
                   const Function<dim>                   *body_force);

    /// One entry per obstacle of the set, in its order; @p velocity in the
    /// constrained velocity layout.
    std::vector<PartialLoad<dim>>
    partial_loads(const DistributedVector<double> &velocity) const;

  private:
    const FlowDiscretization<dim, degree> &discretization;
    const CellCoefficients<dim, double>   &coefficients;
    const ObstacleSet<dim>                &obstacles;
    const double                           penalty;
    const Function<dim>                   *body_force;
  };
} // namespace MeltDEM::Flow

#endif

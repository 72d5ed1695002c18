#ifndef meltdem_flow_flow_postprocessors_h
#define meltdem_flow_flow_postprocessors_h

#include <meltdem/flow/navier_stokes_solver.h>

#include "cell_coefficients.h"
#include "flow_discretization.h"
#include "saddle_point_operator.h"

namespace MeltDEM::Flow
{
  /// Small calculators on a flow state (collective on the mesh's ranks).
  namespace Postprocessors
  {
    /// max |u| over the quadrature points [m/s].
    template <int dim, int degree>
    double
    max_velocity(const FlowDiscretization<dim, degree> &discretization,
                 const DistributedVector<double>       &velocity);

    /// Kinetic energy 1/2 int rho |u|^2, ||div u||_L2 and max |u| of
    /// @p velocity with the densities of @p coefficients, at time @p time.
    template <int dim, int degree>
    FlowStatistics
    statistics(const FlowDiscretization<dim, degree> &discretization,
               const CellCoefficients<dim, double>   &coefficients,
               const DistributedVector<double>       &velocity,
               const double                           time);

    /// The pressure at @p x (any rank may own it); InputError if @p x is
    /// outside the mesh.
    template <int dim, int degree>
    double
    pressure_at(const FlowDiscretization<dim, degree> &discretization,
                const DistributedVector<double>       &pressure,
                const Point<dim>                      &x);

    /**
     * Force of the fluid on the Dirichlet boundary @p id in the residual
     * (volume) form F . e = - R(u_h, p_h; v_e), v_e the velocity test
     * functions of the boundary's DoFs in direction e, for the equation
     * @p op that @p solution satisfies.
     */
    template <int dim, int degree>
    Tensor<1, dim>
    boundary_force(const FlowDiscretization<dim, degree>  &discretization,
                   const SaddlePointOperator<dim, degree> &op,
                   const BlockVector                      &solution,
                   const types::boundary_id                id);

    /// Subtract the integral mean of the pressure @p p.
    template <int dim, int degree>
    void
    remove_mean_pressure(const FlowDiscretization<dim, degree> &discretization,
                         DistributedVector<double>             &p);
  } // namespace Postprocessors
} // namespace MeltDEM::Flow

#endif

#ifndef meltdem_flow_flow_field_output_h
#define meltdem_flow_flow_field_output_h

#include <meltdem/flow/navier_stokes_solver.h>

#include <deal.II/numerics/data_out.h>

namespace MeltDEM::Flow
{
  using namespace dealii;

  /// Attach @p solver's velocity DoFs to @p out and add the committed
  /// velocity (a vector field "velocity") and pressure ("pressure"), in this
  /// order; the scene adds its own fields after them.
  template <int dim, int degree>
  void
  add_flow_fields(DataOut<dim>                          &out,
                  const NavierStokesSolver<dim, degree> &solver);
} // namespace MeltDEM::Flow

#endif

#ifndef meltdem_flow_cell_coefficients_h
#define meltdem_flow_cell_coefficients_h

#include <meltdem/flow/material_field.h>
#include <meltdem/flow/obstacles.h>

#include <deal.II/base/table.h>
#include <deal.II/base/vectorization.h>
#include <deal.II/matrix_free/matrix_free.h>

namespace MeltDEM::Flow
{
  /**
   * Coefficients at the quadrature points of every cell batch of a
   * MatrixFree object: density rho and viscosity mu (MaterialField),
   * reaction sigma = rho (chi / eta + r) [kg/(m^3 s)] (eta: the Brinkman
   * penalty time, r: the time-derivative or relaxation rate, 1/s) and (active
   * mesh only) the source: the penalty source rho chi u_s / eta plus the
   * field's force [N/m^3]. The obstacles are looked up once per cell.
   */
  template <int dim, typename Number>
  struct CellCoefficients
  {
    Table<2, VectorizedArray<Number>>                 rho, mu, sigma;
    Table<2, Tensor<1, dim, VectorizedArray<Number>>> source;
    /// The material field's force alone (empty without one).
    Table<2, Tensor<1, dim, VectorizedArray<Number>>> force;

    /// Fill for the cells of @p mf (FE of @p degree on DoF index
    /// @p dof_index); @p level_cells: @p mf is a multigrid level's (no
    /// source there).
    template <int degree>
    void
    fill(const MatrixFree<dim, Number> &mf,
         const unsigned int             dof_index,
         const double                   penalty,
         const MaterialField<dim>      &material,
         const ObstacleSet<dim>        &obstacles,
         const bool                     level_cells,
         const double                   reaction);
  };
} // namespace MeltDEM::Flow

#endif

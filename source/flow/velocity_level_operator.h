#ifndef meltdem_flow_velocity_level_operator_h
#define meltdem_flow_velocity_level_operator_h

#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/operators.h>
#include <deal.II/matrix_free/tools.h>

#include <functional>

#include "cell_coefficients.h"
#include "flow_discretization.h"
#include "point_kernels.h"

namespace MeltDEM::Flow
{
  /// sigma u - div(viscous flux) on one cell: the velocity block A.
  template <bool symmetric, int dim, int degree, typename Number>
  inline void
  velocity_kernel(FEEvaluation<dim, degree, degree + 1, dim, Number> &phi,
                  const CellCoefficients<dim, Number>                &c,
                  const unsigned int                                  cell)
  {
    using VA           = VectorizedArray<Number>;
    const VA *const mu = &c.mu(cell, 0), *const sigma = &c.sigma(cell, 0);
    Kernels::for_each_point<dim>(phi,
                                 [&](const unsigned int q,
                                     const VA(&v)[dim],
                                     const VA(&g)[dim][dim],
                                     VA(&value)[dim],
                                     VA(&flux)[dim][dim]) {
                                   Kernels::point_viscous_flux<symmetric>(mu[q],
                                                                          g,
                                                                          flux);
                                   for (int d = 0; d < dim; ++d)
                                     value[d] = sigma[q] * v[d];
                                 });
  }

  template <int dim, int degree, typename Number>
  inline void
  velocity_kernel(FEEvaluation<dim, degree, degree + 1, dim, Number> &phi,
                  const CellCoefficients<dim, Number>                &c,
                  const unsigned int                                  cell,
                  const bool                                          symmetric)
  {
    if (symmetric)
      velocity_kernel<true>(phi, c, cell);
    else
      velocity_kernel<false>(phi, c, cell);
  }



  /**
   * The velocity block on a multigrid level (float): the operator that
   * the Chebyshev smoothers see.
   */
  template <int dim, int degree, typename Number>
  class VelocityLevelOperator
    : public MatrixFreeOperators::Base<dim, DistributedVector<Number>>
  {
  public:
    using FEEval = FEEvaluation<dim, degree, degree + 1, dim, Number>;

    /// The level's coefficients (see CellCoefficients) for the penalty
    /// time @p penalty [s] and the reaction rate @p reaction [1/s]; the
    /// viscous form 2 mu eps(u) if @p symmetric_gradient, else mu grad u.
    void
    set_coefficients(const bool                symmetric_gradient,
                     const double              penalty,
                     const MaterialField<dim> &material,
                     const ObstacleSet<dim>   &obst,
                     const double              reaction)
    {
      symmetric = symmetric_gradient;
      coefficients.template fill<degree>(*this->data,
                                         0,
                                         penalty,
                                         material,
                                         obst,
                                         true,
                                         reaction);
    }

    void
    compute_diagonal() override
    {
      this->inverse_diagonal_entries =
        std::make_shared<DiagonalMatrix<DistributedVector<Number>>>();
      DistributedVector<Number> &diagonal =
        this->inverse_diagonal_entries->get_vector();
      this->data->initialize_dof_vector(diagonal);
      MatrixFreeTools::compute_diagonal(*this->data,
                                        diagonal,
                                        &VelocityLevelOperator::local_cell,
                                        this);
      this->set_constrained_entries_to_one(diagonal);
      for (auto &d : diagonal)
        d = std::abs(d) > 0 ? Number(1) / d : Number(1);
    }

  private:
    void
    local_cell(FEEval &phi) const
    {
      phi.evaluate(EvaluationFlags::values | EvaluationFlags::gradients);
      velocity_kernel(phi,
                      coefficients,
                      phi.get_current_cell_index(),
                      symmetric);
      phi.integrate(EvaluationFlags::values | EvaluationFlags::gradients);
    }

    void
    apply_add(DistributedVector<Number>       &dst,
              const DistributedVector<Number> &src) const override
    {
      const std::function<void(const MatrixFree<dim, Number> &,
                               DistributedVector<Number> &,
                               const DistributedVector<Number> &,
                               const std::pair<unsigned int, unsigned int> &)>
        kernel = [&](const MatrixFree<dim, Number>               &mf,
                     DistributedVector<Number>                   &out,
                     const DistributedVector<Number>             &in,
                     const std::pair<unsigned int, unsigned int> &range) {
          FEEval phi(mf);
          for (unsigned int cell = range.first; cell < range.second; ++cell)
            {
              phi.reinit(cell);
              phi.gather_evaluate(in,
                                  EvaluationFlags::values |
                                    EvaluationFlags::gradients);
              velocity_kernel(phi, coefficients, cell, symmetric);
              phi.integrate_scatter(EvaluationFlags::values |
                                      EvaluationFlags::gradients,
                                    out);
            }
        };
      this->data->cell_loop(kernel, dst, src);
    }

    CellCoefficients<dim, Number> coefficients;
    bool                          symmetric = false;
  };
} // namespace MeltDEM::Flow

#endif

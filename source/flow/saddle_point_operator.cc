#include "saddle_point_operator.h"

#include <deal.II/matrix_free/fe_evaluation.h>

#include <functional>
#include <type_traits>

#include "point_kernels.h"

namespace MeltDEM::Flow
{
  template <int dim, int degree>
  SaddlePointOperator<dim, degree>::SaddlePointOperator(
    const Discretization                &discretization,
    const CellCoefficients<dim, double> &coefficients,
    const MomentumLinearization<dim>    &linearization,
    const double                         reaction,
    const bool                           symmetric_gradient,
    const Function<dim>                 *body_force)
    : discretization(discretization)
    , coefficients(coefficients)
    , linearization(linearization)
    , reaction(reaction)
    , symmetric(symmetric_gradient)
    , body_force(body_force)
  {
  }



  template <int dim, int degree>
  void
  SaddlePointOperator<dim, degree>::vmult(BlockVector       &dst,
                                          const BlockVector &src) const
  {
    apply_system(dst, src, Discretization::u_constrained);
    // constrained rows: identity
    for (const auto &i : discretization.constraints_u.get_lines())
      if (dst.block(0).locally_owned_elements().is_element(i.index))
        dst.block(0)[i.index] = src.block(0)[i.index];
  }



  template <int dim, int degree>
  void
  SaddlePointOperator<dim, degree>::apply_system(
    BlockVector       &dst,
    const BlockVector &src,
    const unsigned int u_index) const
  {
    const std::function<void(const MatrixFree<dim, double> &,
                             BlockVector &,
                             const BlockVector &,
                             const std::pair<unsigned int, unsigned int> &)>
      kernel = [&](const MatrixFree<dim, double>               &m,
                   BlockVector                                 &out,
                   const BlockVector                           &in,
                   const std::pair<unsigned int, unsigned int> &range) {
        UEval u(m, u_index);
        PEval p(m, Discretization::p_index);
        for (unsigned int cell = range.first; cell < range.second; ++cell)
          {
            u.reinit(cell);
            p.reinit(cell);
            u.gather_evaluate(in.block(0),
                              EvaluationFlags::values |
                                EvaluationFlags::gradients);
            p.gather_evaluate(in.block(1), EvaluationFlags::values);
            momentum_points(u,
                            cell,
                            [&](const unsigned int q,
                                const VA(&g)[dim][dim],
                                VA(&)[dim],
                                VA(&flux)[dim][dim]) {
                              VA div = g[0][0];
                              for (int d = 1; d < dim; ++d)
                                div += g[d][d];
                              const VA pressure = p.get_value(q);
                              for (int d = 0; d < dim; ++d)
                                flux[d][d] -= pressure;
                              p.submit_value(-div, q);
                            });
            u.integrate_scatter(EvaluationFlags::values |
                                  EvaluationFlags::gradients,
                                out.block(0));
            p.integrate_scatter(EvaluationFlags::values, out.block(1));
          }
      };
    discretization.mf.cell_loop(kernel, dst, src, true);
  }



  template <int dim, int degree>
  void
  SaddlePointOperator<dim, degree>::apply_momentum(
    DistributedVector<double>       &dst,
    const DistributedVector<double> &src) const
  {
    const CellKernel kernel =
      [&](const MatrixFree<dim, double>               &m,
          DistributedVector<double>                   &out,
          const DistributedVector<double>             &in,
          const std::pair<unsigned int, unsigned int> &range) {
        UEval u(m, Discretization::u_constrained);
        for (unsigned int cell = range.first; cell < range.second; ++cell)
          {
            u.reinit(cell);
            u.gather_evaluate(in,
                              EvaluationFlags::values |
                                EvaluationFlags::gradients);
            momentum_points(u, cell, [](auto &&...) {});
            u.integrate_scatter(EvaluationFlags::values |
                                  EvaluationFlags::gradients,
                                out);
          }
      };
    discretization.mf.cell_loop(kernel, dst, src, true);
  }



  template <int dim, int degree>
  void
  SaddlePointOperator<dim, degree>::apply_gradient(
    const Discretization            &discretization,
    DistributedVector<double>       &dst,
    const DistributedVector<double> &p_src)
  {
    const CellKernel kernel =
      [&](const MatrixFree<dim, double>               &m,
          DistributedVector<double>                   &out,
          const DistributedVector<double>             &in,
          const std::pair<unsigned int, unsigned int> &range) {
        UEval u(m, Discretization::u_constrained);
        PEval p(m, Discretization::p_index);
        for (unsigned int cell = range.first; cell < range.second; ++cell)
          {
            u.reinit(cell);
            p.reinit(cell);
            p.gather_evaluate(in, EvaluationFlags::values);
            for (unsigned int q = 0; q < u.n_q_points; ++q)
              {
                SymmetricTensor<2, dim, VectorizedArray<double>> s;
                for (int d = 0; d < dim; ++d)
                  s[d][d] = -p.get_value(q);
                u.submit_symmetric_gradient(s, q);
              }
            u.integrate_scatter(EvaluationFlags::gradients, out);
          }
      };
    discretization.mf.cell_loop(kernel, dst, p_src, true);
  }



  template <int dim, int degree>
  void
  SaddlePointOperator<dim, degree>::assemble_load(
    DistributedVector<double> &dst,
    const unsigned int         u_index) const
  {
    discretization.mf.initialize_dof_vector(dst, u_index);
    UEval u(discretization.mf, u_index);
    for (unsigned int cell = 0; cell < discretization.mf.n_cell_batches();
         ++cell)
      {
        u.reinit(cell);
        for (unsigned int q = 0; q < u.n_q_points; ++q)
          {
            auto f = load(u, cell, q);
            if (linearization.has_history())
              f += coefficients.rho(cell, q) * linearization.history(cell, q);
            u.submit_value(f, q);
          }
        u.integrate_scatter(EvaluationFlags::values, dst);
      }
    dst.compress(VectorOperation::add);
  }



  template <int dim, int degree>
  void
  SaddlePointOperator<dim, degree>::assemble_rhs(BlockVector &rhs,
                                                 BlockVector &lift) const
  {
    lift.update_ghost_values();
    UEval u(discretization.mf, Discretization::u_constrained);
    PEval p(discretization.mf, Discretization::p_index);
    for (unsigned int cell = 0; cell < discretization.mf.n_cell_batches();
         ++cell)
      {
        u.reinit(cell);
        p.reinit(cell);
        u.read_dof_values_plain(lift.block(0));
        u.evaluate(EvaluationFlags::values | EvaluationFlags::gradients);
        // the operator's own momentum terms of u_D, negated
        momentum_points(u,
                        cell,
                        [&](const unsigned int q,
                            const VA(&g)[dim][dim],
                            VA(&value)[dim],
                            VA(&flux)[dim][dim]) {
                          auto f = load(u, cell, q);
                          if (linearization.has_history())
                            f += coefficients.rho(cell, q) *
                                 linearization.history(cell, q);
                          for (int d = 0; d < dim; ++d)
                            {
                              value[d] = f[d] - value[d];
                              for (int e = 0; e < dim; ++e)
                                flux[d][e] = -flux[d][e];
                            }
                          VA div = g[0][0];
                          for (int d = 1; d < dim; ++d)
                            div += g[d][d];
                          p.submit_value(div, q);
                        });
        u.integrate_scatter(EvaluationFlags::values |
                              EvaluationFlags::gradients,
                            rhs.block(0));
        p.integrate_scatter(EvaluationFlags::values, rhs.block(1));
      }
    rhs.compress(VectorOperation::add);
    lift.zero_out_ghost_values();
  }



  template class SaddlePointOperator<2, 2>;
  template class SaddlePointOperator<2, 3>;
  template class SaddlePointOperator<3, 2>;
  template class SaddlePointOperator<3, 3>;
} // namespace MeltDEM::Flow

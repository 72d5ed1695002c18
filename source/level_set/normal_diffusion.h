#ifndef meltdem_source_level_set_normal_diffusion_h
#define meltdem_source_level_set_normal_diffusion_h

// The implicit part of the semi-implicit conservative reinitialisation
// (private to source/level_set, LevelSetData::reinitialization_diffusion).
#include <deal.II/base/table.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/diagonal_matrix.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>
#include <deal.II/matrix_free/tools.h>

#include <functional>

namespace MeltDEM::LevelSet
{
  /**
   * A = M + c K_n, K_n(w, v) = int (grad w . n) (grad v . n) dx: the mass
   * matrix plus the diffusion along the fixed unit field n (given at the
   * quadrature points of the MatrixFree object), c = dtau eps [m^2] for the
   * pseudo-time step dtau [m] and the profile thickness eps [m]. Natural
   * boundary conditions, as in the explicit reinitialisation. Solved by CG
   * with the operator's exact diagonal (its condition number is about
   * 1 + c lambda_max(M^-1 K), 30 at dtau = eps on a profile of one node
   * spacing, Q2).
   */
  template <int dim, int degree>
  class NormalDiffusionOperator
  {
  public:
    using Vector  = LinearAlgebra::distributed::Vector<double>;
    using Eval    = FEEvaluation<dim, degree, degree + 1, 1, double>;
    using VA      = VectorizedArray<double>;
    using QVector = Table<2, Tensor<1, dim, VA>>;

    /// Bind to @p mf (DoFHandler 0, its @p constraints), the direction
    /// @p n (kept by reference) and the coefficient @p c [m^2]; computes
    /// the diagonal.
    void
    reinit(const MatrixFree<dim, double>   &mf,
           const AffineConstraints<double> &constraints,
           const QVector                   &n,
           const double                     c)
    {
      matrix_free       = &mf;
      this->constraints = &constraints;
      direction         = &n;
      coefficient       = c;
      mf.initialize_dof_vector(diagonal_inverse);
      MatrixFreeTools::compute_diagonal(
        mf,
        diagonal_inverse,
        std::function<void(Eval &)>([this](Eval &p) {
          p.evaluate(EvaluationFlags::values | EvaluationFlags::gradients);
          quadrature_apply(p);
          p.integrate(EvaluationFlags::values | EvaluationFlags::gradients);
        }));
      for (auto &d : diagonal_inverse)
        d = d > 0 ? 1. / d : 1.;
    }

    void
    vmult(Vector &dst, const Vector &src) const
    {
      const auto flags = EvaluationFlags::values | EvaluationFlags::gradients;
      src.update_ghost_values();
      dst = 0;
      Eval p(*matrix_free);
      for (unsigned int cell = 0; cell < matrix_free->n_cell_batches(); ++cell)
        {
          p.reinit(cell);
          p.gather_evaluate(src, flags);
          quadrature_apply(p);
          p.integrate_scatter(flags, dst);
        }
      dst.compress(VectorOperation::add);
    }

    /// x = A^{-1} @p rhs to the relative @p tolerance, starting from @p x
    /// (a good guess: the previous pseudo-time level); hanging nodes
    /// distributed.
    void
    solve(Vector &x, const Vector &rhs, const double tolerance) const
    {
      const double norm = rhs.l2_norm();
      if (norm == 0)
        {
          x = 0;
          return;
        }
      DiagonalMatrix<Vector> jacobi(diagonal_inverse);
      SolverControl          control(1000, tolerance * norm, false, false);
      SolverCG<Vector>       cg(control);
      constraints->set_zero(x);
      cg.solve(*this, x, rhs, jacobi);
      constraints->distribute(x);
    }

  private:
    /// w v + c (grad w . n)(grad v . n) at the points of the evaluated @p p
    void
    quadrature_apply(Eval &p) const
    {
      const unsigned int cell = p.get_current_cell_index();
      for (unsigned int q = 0; q < p.n_q_points; ++q)
        {
          const Tensor<1, dim, VA> &nq = (*direction)(cell, q);
          p.submit_value(p.get_value(q), q);
          p.submit_gradient(coefficient * (p.get_gradient(q) * nq) * nq, q);
        }
    }

    const MatrixFree<dim, double>   *matrix_free = nullptr;
    const AffineConstraints<double> *constraints = nullptr;
    const QVector                   *direction   = nullptr;
    double                           coefficient = 0;
    Vector                           diagonal_inverse;
  };
} // namespace MeltDEM::LevelSet

#endif

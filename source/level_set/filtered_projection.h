#ifndef meltdem_source_level_set_filtered_projection_h
#define meltdem_source_level_set_filtered_projection_h

// The projection of the normal and the curvature with a Helmholtz filter
// (private to source/level_set, LevelSetData::normal_filter and
// curvature_filter).
#include <deal.II/base/table.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/diagonal_matrix.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>
#include <deal.II/matrix_free/tools.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace MeltDEM::LevelSet
{
  /**
   * x = (M + l^2 K)^{-1} rhs: the L2 projection onto the level set's space
   * with a Helmholtz filter of length l [m] (M the mass, K the stiffness
   * matrix, natural boundary conditions). A Fourier mode of wavelength
   * lambda is damped by 1 / (1 + (2 pi l / lambda)^2): the node-to-node
   * noise of a field computed from the discrete profile is removed while a
   * curvature that varies over many nodes passes almost unchanged (the
   * damping of the normals and curvature in adaflo and MeltPoolDG). l = 0
   * is the plain mass solve. CG with the operator's diagonal.
   */
  template <int dim, int degree>
  class HelmholtzFilter
  {
  public:
    using Vector = LinearAlgebra::distributed::Vector<double>;
    using Eval   = FEEvaluation<dim, degree, degree + 1, 1, double>;

    /// Bind to @p mf (DoFHandler 0) and its @p constraints; compute the
    /// diagonal for the filter length @p length [m].
    void
    reinit(const MatrixFree<dim, double>   &mf,
           const AffineConstraints<double> &constraints,
           const double                     length)
    {
      matrix_free          = &mf;
      this->constraints    = &constraints;
      squared_length       = length * length;
      const double l2      = squared_length;
      const auto   operate = [l2](Eval &p) { local_apply(p, l2); };
      mf.initialize_dof_vector(diagonal_inverse);
      MatrixFreeTools::compute_diagonal(mf,
                                        diagonal_inverse,
                                        std::function<void(Eval &)>(operate));
      for (auto &d : diagonal_inverse)
        d = d > 0 ? 1. / d : 1.;
    }

    void
    vmult(Vector &dst, const Vector &src) const
    {
      src.update_ghost_values();
      dst = 0;
      Eval                                   p(*matrix_free);
      const EvaluationFlags::EvaluationFlags flags =
        squared_length > 0 ?
          EvaluationFlags::values | EvaluationFlags::gradients :
          EvaluationFlags::values;
      for (unsigned int cell = 0; cell < matrix_free->n_cell_batches(); ++cell)
        {
          p.reinit(cell);
          p.gather_evaluate(src, flags);
          local_apply(p, squared_length, false);
          p.integrate_scatter(flags, dst);
        }
      dst.compress(VectorOperation::add);
    }

    /// x = (M + l^2 K)^{-1} @p rhs to the relative @p tolerance, hanging
    /// nodes distributed.
    void
    solve(Vector &x, const Vector &rhs, const double tolerance) const
    {
      x.reinit(diagonal_inverse);
      const double norm = rhs.l2_norm();
      if (norm == 0)
        return;
      DiagonalMatrix<Vector> jacobi(diagonal_inverse);
      SolverControl          control(1000, tolerance * norm, false, false);
      SolverCG<Vector>       cg(control);
      cg.solve(*this, x, rhs, jacobi);
      constraints->distribute(x);
    }

  private:
    /// values and (for l > 0) gradients of w (v + l^2 grad v) at the points
    static void
    local_apply(Eval &p, const double l2, const bool evaluate = true)
    {
      const EvaluationFlags::EvaluationFlags flags =
        l2 > 0 ? EvaluationFlags::values | EvaluationFlags::gradients :
                 EvaluationFlags::values;
      if (evaluate)
        p.evaluate(flags);
      for (unsigned int q = 0; q < p.n_q_points; ++q)
        {
          p.submit_value(p.get_value(q), q);
          if (l2 > 0)
            p.submit_gradient(l2 * p.get_gradient(q), q);
        }
      if (evaluate)
        p.integrate(flags);
    }

    const MatrixFree<dim, double>   *matrix_free    = nullptr;
    const AffineConstraints<double> *constraints    = nullptr;
    double                           squared_length = 0;
    Vector                           diagonal_inverse;
  };

  /**
   * @p out = the filtered projection of the vector field @p n given at the
   * quadrature points of @p mf (one scalar field per component), ghosted.
   */
  template <int dim, int degree>
  void
  project_vector_field(
    const MatrixFree<dim, double>                               &mf,
    const HelmholtzFilter<dim, degree>                          &filter,
    const Table<2, Tensor<1, dim, VectorizedArray<double>>>     &n,
    std::array<LinearAlgebra::distributed::Vector<double>, dim> &out,
    const double                                                 tolerance)
  {
    typename HelmholtzFilter<dim, degree>::Eval p(mf);
    for (int c = 0; c < dim; ++c)
      {
        LinearAlgebra::distributed::Vector<double> rhs;
        mf.initialize_dof_vector(rhs);
        for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
          {
            p.reinit(cell);
            for (unsigned int q = 0; q < p.n_q_points; ++q)
              p.submit_value(n(cell, q)[c], q);
            p.integrate_scatter(EvaluationFlags::values, rhs);
          }
        rhs.compress(VectorOperation::add);
        filter.solve(out[c], rhs, tolerance);
        out[c].update_ghost_values();
      }
  }

  /// The values of a vector field stored as one scalar field per component
  /// (ghosted), read cell batch by cell batch at the quadrature points.
  template <int dim, int degree>
  struct ComponentValues
  {
    using Eval = typename HelmholtzFilter<dim, degree>::Eval;

    ComponentValues(
      const MatrixFree<dim, double>                                     &mf,
      const std::array<LinearAlgebra::distributed::Vector<double>, dim> &v)
      : fields(v)
      , p(dim, Eval(mf))
    {
    }

    void
    reinit(const unsigned int cell)
    {
      for (int c = 0; c < dim; ++c)
        {
          p[c].reinit(cell);
          p[c].gather_evaluate(fields[c], EvaluationFlags::values);
        }
    }

    Tensor<1, dim, VectorizedArray<double>>
    value(const unsigned int q) const
    {
      Tensor<1, dim, VectorizedArray<double>> v;
      for (int c = 0; c < dim; ++c)
        v[c] = p[c].get_value(q);
      return v;
    }

    const std::array<LinearAlgebra::distributed::Vector<double>, dim> &fields;
    std::vector<Eval>                                                  p;
  };

  /// The unit vectors of the field @p v (one ghosted vector per component)
  /// at the quadrature points of @p mf.
  template <int dim, int degree>
  Table<2, Tensor<1, dim, VectorizedArray<double>>>
  unit_vectors_at_points(
    const MatrixFree<dim, double>                                     &mf,
    const std::array<LinearAlgebra::distributed::Vector<double>, dim> &v)
  {
    using VA = VectorizedArray<double>;
    ComponentValues<dim, degree> values(mf, v);
    Table<2, Tensor<1, dim, VA>> n(mf.n_cell_batches(), values.p[0].n_q_points);
    for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
      {
        values.reinit(cell);
        for (unsigned int q = 0; q < values.p[0].n_q_points; ++q)
          {
            const Tensor<1, dim, VA> vq = values.value(q);
            n(cell, q)                  = vq / std::max(vq.norm(), VA(1e-10));
          }
      }
    return n;
  }

  /**
   * @p kappa = the filtered projection of -div n of the field @p n (one
   * ghosted vector per component): int w kappa + l^2 int grad w . grad
   * kappa = int grad w . n (boundary terms dropped), ghosted.
   */
  template <int dim, int degree>
  void
  project_negative_divergence(
    const MatrixFree<dim, double>                                     &mf,
    const HelmholtzFilter<dim, degree>                                &filter,
    const std::array<LinearAlgebra::distributed::Vector<double>, dim> &n,
    LinearAlgebra::distributed::Vector<double>                        &kappa,
    const double tolerance)
  {
    using Eval = typename HelmholtzFilter<dim, degree>::Eval;
    LinearAlgebra::distributed::Vector<double> rhs;
    mf.initialize_dof_vector(rhs);
    Eval                         p(mf);
    ComponentValues<dim, degree> values(mf, n);
    for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
      {
        p.reinit(cell);
        values.reinit(cell);
        for (unsigned int q = 0; q < p.n_q_points; ++q)
          p.submit_gradient(values.value(q), q);
        p.integrate_scatter(EvaluationFlags::gradients, rhs);
      }
    rhs.compress(VectorOperation::add);
    filter.solve(kappa, rhs, tolerance);
    kappa.update_ghost_values();
  }
} // namespace MeltDEM::LevelSet

#endif

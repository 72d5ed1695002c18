#ifndef meltdem_flow_saddle_point_operator_h
#define meltdem_flow_saddle_point_operator_h

#include <deal.II/base/function.h>
#include <deal.II/base/table.h>
#include <deal.II/lac/vector.h>
#include <deal.II/matrix_free/fe_evaluation.h>

#include <functional>
#include <type_traits>

#include "cell_coefficients.h"
#include "flow_discretization.h"
#include "point_kernels.h"

namespace MeltDEM::Flow
{
  /// A vector field at the quadrature points of every cell batch.
  template <int dim>
  using QuadratureVectorField =
    Table<2, Tensor<1, dim, VectorizedArray<double>>>;
  /// A rank-2 tensor field at the quadrature points of every cell batch.
  template <int dim>
  using QuadratureTensorField =
    Table<2, Tensor<2, dim, VectorizedArray<double>>>;

  /**
   * The terms of the momentum equation that one linear solve takes from
   * earlier states, each empty when absent: the advecting velocity a of
   * rho (a . grad) u (a time extrapolation, or the Newton iterate u_k), the
   * gradient grad u_k of the Newton term rho (u . grad) u_k, and the momentum
   * source per density of earlier states (r u_k + (u_k . grad) u_k for a
   * Newton step, (c1 u^n - c2 u^{n-1}) / dt for BDF2) [m/s^2].
   */
  template <int dim>
  struct MomentumLinearization
  {
    QuadratureVectorField<dim> advection;
    QuadratureTensorField<dim> newton_gradient;
    QuadratureVectorField<dim> history;

    bool
    has_advection() const
    {
      return advection.size(0) > 0;
    }
    bool
    has_newton() const
    {
      return newton_gradient.size(0) > 0;
    }
    bool
    has_history() const
    {
      return history.size(0) > 0;
    }
  };

  /**
   * The discrete Navier-Stokes saddle-point operator
   *   [A B^T; B 0],  A u = (sigma + rho r) u - div(flux(u)) + rho ((a . grad)
   *   u + (u . grad) u_k),  B u = -div u,
   * with the viscous flux 2 mu eps(u) or mu grad u, matrix-free on the
   * active mesh for the coefficients and the linearization it is given
   * (both referenced, not copied), and the right-hand sides that go with it:
   * body force, penalty source and the earlier states' momentum.
   */
  template <int dim, int degree>
  class SaddlePointOperator
  {
  public:
    using Discretization = FlowDiscretization<dim, degree>;

    /// @p reaction: the rate r [1/s] of the term rho r u (c0 / dt of a time
    /// step, a Newton relaxation; 0 for a steady solve), added to the
    /// coefficients' sigma.
    SaddlePointOperator(const Discretization                &discretization,
                        const CellCoefficients<dim, double> &coefficients,
                        const MomentumLinearization<dim>    &linearization,
                        const double                         reaction,
                        const bool                           symmetric_gradient,
                        const Function<dim>                 *body_force);

    /// dst = [A B^T; B 0] src on the constrained velocity space, identity
    /// on the constrained rows (the operator FGMRES sees).
    void
    vmult(BlockVector &dst, const BlockVector &src) const;

    /**
     * dst = [A B^T; B 0] src on the velocity space @p u_index (constrained:
     * the system; plain: the residual of every velocity DoF).
     */
    void
    apply_system(BlockVector       &dst,
                 const BlockVector &src,
                 const unsigned int u_index) const;

    /// dst = A u: the momentum (velocity) block alone, constrained space.
    void
    apply_momentum(DistributedVector<double>       &dst,
                   const DistributedVector<double> &src) const;

    /// dst = B^T p (velocity space, constrained): independent of the
    /// coefficients, so the preconditioner uses it without an operator.
    static void
    apply_gradient(const Discretization            &discretization,
                   DistributedVector<double>       &dst,
                   const DistributedVector<double> &p_src);

    /// Load vector: body force, penalty source and the earlier states'
    /// momentum, on velocity space @p u_index.
    void
    assemble_load(DistributedVector<double> &dst,
                  const unsigned int         u_index) const;

    /**
     * Right-hand side of the homogeneous problem for u_0 = u - u_D:
     * velocity rows f + penalty source - a(u_D, v), pressure rows
     * int q div u_D, with u_D = @p lift the lifting of the Dirichlet values
     * (read without constraints, so the values on constrained DoFs count).
     */
    void
    assemble_rhs(BlockVector &rhs, BlockVector &lift) const;

  private:
    using UEval = FEEvaluation<dim, degree, degree + 1, dim, double>;
    using PEval = FEEvaluation<dim, degree - 1, degree + 1, 1, double>;
    using VA    = VectorizedArray<double>;
    /// A cell loop kernel from one vector to another (deal.II 9.4's
    /// cell_loop() needs the std::function).
    using CellKernel =
      std::function<void(const MatrixFree<dim, double> &,
                         DistributedVector<double> &,
                         const DistributedVector<double> &,
                         const std::pair<unsigned int, unsigned int> &)>;

    /// The momentum terms at every point of the evaluated @p u on @p cell,
    /// then extra(q, g, value, flux) (g: the physical velocity gradient;
    /// e.g. the pressure coupling), submitted in place.
    template <typename Extra>
    DEAL_II_ALWAYS_INLINE inline void
    momentum_points(UEval &u, const unsigned int cell, const Extra &extra) const
    {
      with_viscous_form([&](auto form) {
        constexpr bool symmetric = decltype(form)::value;
        Kernels::for_each_point<dim>(
          u,
          [&](const unsigned int q,
              const VA(&v)[dim],
              const VA(&g)[dim][dim],
              VA(&value)[dim],
              VA(&flux)[dim][dim]) {
            momentum_terms<symmetric>(cell, q, v, g, value, flux);
            extra(q, g, value, flux);
          });
      });
    }

    /// Calls f(std::true_type()) for the symmetric viscous form 2 mu eps(u),
    /// f(std::false_type()) for the Laplace form mu grad u.
    template <typename F>
    void
    with_viscous_form(const F &f) const
    {
      if (symmetric)
        f(std::true_type());
      else
        f(std::false_type());
    }

    /**
     * The momentum terms at point q of @p cell from the values v and the
     * physical gradients g: the viscous flux and
     * sigma u + rho ((a . grad) u + (u . grad) u_k) (the advection and
     * Newton terms when set).
     */
    template <bool symmetric>
    DEAL_II_ALWAYS_INLINE inline void
    momentum_terms(const unsigned int cell,
                   const unsigned int q,
                   const VA (&v)[dim],
                   const VA (&g)[dim][dim],
                   VA (&value)[dim],
                   VA (&flux)[dim][dim]) const
    {
      Kernels::point_viscous_flux<symmetric>(coefficients.mu(cell, q), g, flux);
      const VA sigma =
        coefficients.sigma(cell, q) + coefficients.rho(cell, q) * reaction;
      for (int d = 0; d < dim; ++d)
        value[d] = sigma * v[d];
      if (linearization.has_advection() || linearization.has_newton())
        {
          const VA rho = coefficients.rho(cell, q);
          // value += rho m x (m: dim x dim, x: dim; arrays or tensors)
          const auto add_product = [&](const auto &m, const auto &x) {
            for (int d = 0; d < dim; ++d)
              {
                VA c = m[d][0] * x[0];
                for (int e = 1; e < dim; ++e)
                  c += m[d][e] * x[e];
                value[d] += rho * c;
              }
          };
          if (linearization.has_advection())
            add_product(g, linearization.advection(cell, q));
          if (linearization.has_newton())
            add_product(linearization.newton_gradient(cell, q), v);
        }
    }

    /// Body force plus penalty source rho chi u_s / eta at a quadrature point.
    Tensor<1, dim, VectorizedArray<double>>
    load(const UEval &u, const unsigned int cell, const unsigned int q) const
    {
      Tensor<1, dim, VectorizedArray<double>> f = coefficients.source(cell, q);
      if (body_force)
        {
          // one vector_value() per point (a field function looks the point
          // up once, not once per component)
          dealii::Vector<double> value(dim);
          for (unsigned int v = 0;
               v < discretization.mf.n_active_entries_per_cell_batch(cell);
               ++v)
            {
              body_force->vector_value(Kernels::lane_point<dim>(u, q, v),
                                       value);
              for (int d = 0; d < dim; ++d)
                f[d][v] += value[d];
            }
        }
      return f;
    }


    const Discretization                &discretization;
    const CellCoefficients<dim, double> &coefficients;
    const MomentumLinearization<dim>    &linearization;
    const double                         reaction;
    const bool                           symmetric;
    const Function<dim>                 *body_force;
  };
} // namespace MeltDEM::Flow

#endif

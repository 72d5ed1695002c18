#ifndef meltdem_flow_point_kernels_h
#define meltdem_flow_point_kernels_h

// Point loops of the matrix-free flow operators on FEEvaluation's raw arrays,
// and the lane helpers of the obstacle lookup (private to the flow module).

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/point.h>
#include <deal.II/matrix_free/fe_evaluation.h>

#include <type_traits>

namespace MeltDEM::Flow::Kernels
{
  using namespace dealii;

  /// Quadrature point @p q of lane @p v of an FEEvaluation.
  template <int dim, typename FEEval>
  inline Point<dim>
  lane_point(const FEEval &phi, const unsigned int q, const unsigned int v)
  {
    Point<dim> x;
    for (int d = 0; d < dim; ++d)
      x[d] = phi.quadrature_point(q)[d][v];
    return x;
  }

  /// Bounding box of the quadrature points of lane @p v (for the obstacle
  /// lookup).
  template <int dim, typename FEEval>
  BoundingBox<dim>
  lane_box(const FEEval &phi, const unsigned int v)
  {
    Point<dim> lo = lane_point<dim>(phi, 0, v), hi = lo;
    for (unsigned int q = 1; q < phi.n_q_points; ++q)
      {
        const Point<dim> x = lane_point<dim>(phi, q, v);
        for (int d = 0; d < dim; ++d)
          {
            lo[d] = std::min(lo[d], x[d]);
            hi[d] = std::max(hi[d], x[d]);
          }
      }
    return BoundingBox<dim>({lo, hi});
  }

  /**
   * Debug builds of deal.II check in integrate() that every point's data
   * was submitted; the raw point loop below writes the arrays directly, so
   * it sets those flags by one submission at point 0 whose entries it then
   * restores. Nothing happens in release builds.
   */
  template <int dim, typename FEEval>
  inline void
  mark_raw_submission(FEEval &phi)
  {
#ifdef DEBUG
    using VA = std::remove_reference_t<decltype(*phi.begin_values())>;
    const unsigned int nq = phi.n_q_points;
    VA *vals = phi.begin_values(), *grads = phi.begin_gradients();
    VA  saved_v[dim], saved_g[dim * dim];
    for (int c = 0; c < dim; ++c)
      saved_v[c] = vals[c * nq];
    for (int i = 0; i < dim * dim; ++i)
      saved_g[i] = grads[i * nq];
    phi.submit_value(typename FEEval::value_type(), 0);
    phi.submit_gradient(typename FEEval::gradient_type(), 0);
    for (int c = 0; c < dim; ++c)
      vals[c * nq] = saved_v[c];
    for (int i = 0; i < dim * dim; ++i)
      grads[i * nq] = saved_g[i];
#else
    (void)phi;
#endif
  }

  /**
   * The point loop of a vector-valued (dim components) cell integral on
   * FEEvaluation's raw arrays, for the geometry kind @p geometry (0:
   * Cartesian, diagonal inverse Jacobian J; 1: affine, J constant; 2:
   * general, J per point). At point q, kernel(q, v, g, value, flux) gets
   * the values v[c] and the physical gradients g[c][d] = du_c/dx_d and
   * returns the terms tested with the shape functions (value) and with
   * their gradients (flux); they are scaled by JxW and mapped back with
   * J^T in place, as submit_value() and submit_gradient() would do.
   *
   * Why not get_gradient()/submit_gradient(): with deal.II built without
   * SIMD (one lane) the tensors they return and take went through the
   * stack with mismatched load and store widths (store-forwarding stalls,
   * measured with perf): the point loop took twice the sum factorisation.
   */
  template <int geometry, int dim, typename FEEval, typename Kernel>
  DEAL_II_ALWAYS_INLINE inline void
  raw_point_loop(FEEval &phi, const Kernel &kernel)
  {
    using VA = std::remove_reference_t<decltype(*phi.begin_values())>;
    const unsigned int nq    = phi.n_q_points;
    VA *const          vals  = phi.begin_values();
    VA *const          grads = phi.begin_gradients();
    VA                 jac[dim][dim];
    const auto         load_jacobian = [&](const unsigned int q) {
      const auto j = phi.inverse_jacobian(q);
      for (int d = 0; d < dim; ++d)
        for (int e = 0; e < dim; ++e)
          jac[d][e] = j[d][e];
    };
    if (geometry < 2)
      load_jacobian(0);
    for (unsigned int q = 0; q < nq; ++q)
      {
        if (geometry == 2)
          load_jacobian(q);
        const VA jxw = phi.JxW(q);
        VA       v[dim], g[dim][dim], value[dim], flux[dim][dim];
        for (int c = 0; c < dim; ++c)
          {
            v[c] = vals[c * nq + q];
            for (int d = 0; d < dim; ++d)
              if (geometry == 0)
                g[c][d] = jac[d][d] * grads[(c * dim + d) * nq + q];
              else
                {
                  g[c][d] = jac[d][0] * grads[(c * dim) * nq + q];
                  for (int e = 1; e < dim; ++e)
                    g[c][d] += jac[d][e] * grads[(c * dim + e) * nq + q];
                }
          }
        kernel(q, v, g, value, flux);
        for (int c = 0; c < dim; ++c)
          {
            vals[c * nq + q] = value[c] * jxw;
            for (int d = 0; d < dim; ++d)
              if (geometry == 0)
                grads[(c * dim + d) * nq + q] = flux[c][d] * (jac[d][d] * jxw);
              else
                {
                  VA t = jac[0][d] * flux[c][0];
                  for (int e = 1; e < dim; ++e)
                    t += jac[e][d] * flux[c][e];
                  grads[(c * dim + d) * nq + q] = t * jxw;
                }
          }
      }
  }

  /// raw_point_loop() with the geometry kind of @p phi's current cell.
  template <int dim, typename FEEval, typename Kernel>
  DEAL_II_ALWAYS_INLINE inline void
  for_each_point(FEEval &phi, const Kernel &kernel)
  {
    mark_raw_submission<dim>(phi);
    const auto type = phi.get_cell_type();
    if (type == internal::MatrixFreeFunctions::cartesian)
      raw_point_loop<0, dim>(phi, kernel);
    else if (type == internal::MatrixFreeFunctions::affine)
      raw_point_loop<1, dim>(phi, kernel);
    else
      raw_point_loop<2, dim>(phi, kernel);
  }

  /// Viscous flux at a point from the physical gradient g: 2 mu eps(u)
  /// (symmetric form, needed for variable viscosity; natural condition:
  /// zero traction) or mu grad u (Laplace form, constant viscosity; the
  /// classical do-nothing outflow (mu grad u - p I) n = 0).
  template <bool symmetric, int dim, typename VA>
  DEAL_II_ALWAYS_INLINE inline void
  point_viscous_flux(const VA mu, const VA (&g)[dim][dim], VA (&flux)[dim][dim])
  {
    for (int d = 0; d < dim; ++d)
      for (int e = 0; e < dim; ++e)
        flux[d][e] = symmetric ? mu * (g[d][e] + g[e][d]) : mu * g[d][e];
  }

} // namespace MeltDEM::Flow::Kernels

#endif

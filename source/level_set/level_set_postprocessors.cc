#include "level_set_postprocessors.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/matrix_free/fe_evaluation.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace MeltDEM::LevelSet
{
  template <int dim, int degree>
  LevelSetStatistics
  volume_statistics(const MatrixFree<dim, double>                    &mf,
                    const LinearAlgebra::distributed::Vector<double> &phi,
                    const double                                      t)
  {
    FEEvaluation<dim, degree, degree + 1, 1, double> p(mf);
    double                                           volume = 0;
    for (unsigned int cell = 0; cell < mf.n_cell_batches(); ++cell)
      {
        p.reinit(cell);
        p.gather_evaluate(phi, EvaluationFlags::values);
        for (unsigned int q = 0; q < p.n_q_points; ++q)
          for (unsigned int v = 0; v < mf.n_active_entries_per_cell_batch(cell);
               ++v)
            volume += p.get_value(q)[v] * p.JxW(q)[v];
      }
    const MPI_Comm     comm = phi.get_mpi_communicator();
    LevelSetStatistics s;
    s.time    = t;
    s.volume  = Utilities::MPI::sum(volume, comm);
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (const double x : phi)
      {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    s.min = Utilities::MPI::min(lo, comm);
    s.max = Utilities::MPI::max(hi, comm);
    return s;
  }



  namespace
  {
    /// Unit-cell lattice of (m + 1)^dim points, x fastest.
    template <int dim>
    Quadrature<dim>
    unit_lattice(const unsigned int m)
    {
      std::vector<Point<dim>> unit;
      const unsigned int      n = Utilities::pow(m + 1, dim);
      for (unsigned int k = 0; k < n; ++k)
        {
          Point<dim>   p;
          unsigned int r = k;
          for (int d = 0; d < dim; ++d, r /= m + 1)
            p[d] = double(r % (m + 1)) / m;
          unit.push_back(p);
        }
      return Quadrature<dim>(unit);
    }

    /// Accumulates the sharp phase over the subsquares or subcubes of cells.
    template <int dim>
    struct SharpPhaseSums
    {
      double volume = 0, length = 0;
      /// the direction of lowest and highest
      Tensor<1, dim> up;
      double         lowest  = std::numeric_limits<double>::max();
      double         highest = -std::numeric_limits<double>::max();
      Tensor<1, dim> moment, momentum;

      /**
       * 2D subsquare with corners @p x (counter-clockwise), level-set values
       * @p v and velocities @p u: the polygon {phi > 1/2} (phi linear along
       * the edges), its area and first moment by the shoelace formulas, and
       * int u dA = area u(c), u bilinear in the subsquare and c the
       * polygon's centroid in the subsquare's local coordinates.
       */
      void
      add_subsquare(const Point<dim> (&x)[4],
                    const double (&v)[4],
                    const Tensor<1, dim> (&u)[4])
      {
        static const double   local_corner[4][2] = {{0, 0},
                                                    {1, 0},
                                                    {1, 1},
                                                    {0, 1}};
        std::vector<Point<2>> polygon, local;
        Point<2>              crossing[4];
        bool                  crosses[4], inside[4];
        for (unsigned int k = 0; k < 4; ++k)
          inside[k] = v[k] > 0.5;
        for (unsigned int k = 0; k < 4; ++k)
          {
            const unsigned int b = (k + 1) % 4;
            const Point<2>     pa(x[k][0], x[k][1]), pb(x[b][0], x[b][1]);
            const Point<2>     la(local_corner[k][0], local_corner[k][1]),
              lb(local_corner[b][0], local_corner[b][1]);
            if (inside[k])
              {
                polygon.push_back(pa);
                local.push_back(la);
              }
            crosses[k] = inside[k] != inside[b];
            if (crosses[k])
              {
                const double w = (0.5 - v[k]) / (v[b] - v[k]);
                crossing[k]    = pa + w * (pb - pa);
                polygon.push_back(crossing[k]);
                local.push_back(la + w * (lb - la));
                const double h =
                  crossing[k][0] * up[0] + crossing[k][1] * up[1];
                lowest  = std::min(lowest, h);
                highest = std::max(highest, h);
              }
          }
        double   area = 0, local_area = 0;
        Point<2> first, local_first;
        for (unsigned int k = 0; k < polygon.size(); ++k)
          {
            const Point<2> &p0 = polygon[k],
                           &p1 = polygon[(k + 1) % polygon.size()];
            const Point<2> &l0 = local[k], &l1 = local[(k + 1) % local.size()];
            const double    c  = p0[0] * p1[1] - p1[0] * p0[1];
            const double    cl = l0[0] * l1[1] - l1[0] * l0[1];
            area += 0.5 * c;
            local_area += 0.5 * cl;
            for (unsigned int d = 0; d < 2; ++d)
              {
                first[d] += (p0[d] + p1[d]) * c / 6.;
                local_first[d] += (l0[d] + l1[d]) * cl / 6.;
              }
          }
        volume += area;
        for (unsigned int d = 0; d < 2; ++d)
          moment[d] += first[d];
        if (local_area > 1e-14)
          {
            const double s = local_first[0] / local_area,
                         t = local_first[1] / local_area;
            momentum += area * ((1 - s) * (1 - t) * u[0] + s * (1 - t) * u[1] +
                                s * t * u[2] + (1 - s) * t * u[3]);
          }
        // segments: around each inside corner whose two edges both cross
        // (the saddle: two segments)
        unsigned int n_crossings = 0;
        for (unsigned int k = 0; k < 4; ++k)
          n_crossings += crosses[k];
        if (n_crossings == 2)
          {
            Point<2> ends[2];
            for (unsigned int k = 0, e = 0; k < 4; ++k)
              if (crosses[k])
                ends[e++] = crossing[k];
            length += ends[0].distance(ends[1]);
          }
        else if (n_crossings == 4)
          for (unsigned int k = 0; k < 4; ++k)
            if (inside[k])
              length += crossing[(k + 3) % 4].distance(crossing[k]);
      }

      /**
       * 3D tetrahedron with corners @p x, values @p v and velocities @p u,
       * phi linear in it: the part {phi > 1/2} (a tetrahedron, a prism or
       * the tetrahedron less one) exactly, its volume, first moment and
       * int u dV (u linear), and the area of the plane piece phi = 1/2.
       */
      void
      add_tetrahedron(const Point<dim> (&x)[4],
                      const double (&v)[4],
                      const Tensor<1, dim> (&u)[4])
      {
        if constexpr (dim == 3)
          {
            unsigned int in[4], out[4], n_in = 0, n_out = 0;
            for (unsigned int k = 0; k < 4; ++k)
              (v[k] > 0.5 ? in[n_in++] : out[n_out++]) = k;
            if (n_in == 0)
              return;
            // the point phi = 1/2 on the edge from corner i to corner o
            const auto crossing = [&](const unsigned int i,
                                      const unsigned int o) {
              const double   w = (0.5 - v[i]) / (v[o] - v[i]);
              const Point<3> p = x[i] + w * (x[o] - x[i]);
              lowest           = std::min(lowest, p * up);
              highest          = std::max(highest, p * up);
              return p;
            };
            const Tensor<1, 3> tet_u = 0.25 * (u[0] + u[1] + u[2] + u[3]);
            // the barycentric weights of point p in the tetrahedron x
            const auto velocity_at = [&](const Point<3> &p) {
              Tensor<2, 3> e;
              for (unsigned int k = 0; k < 3; ++k)
                for (unsigned int d = 0; d < 3; ++d)
                  e[d][k] = x[k + 1][d] - x[0][d];
              const Tensor<1, 3> l = invert(e) * (p - x[0]);
              return (1 - l[0] - l[1] - l[2]) * u[0] + l[0] * u[1] +
                     l[1] * u[2] + l[2] * u[3];
            };
            double       part = 0;
            Tensor<1, 3> first;
            const auto   add = [&](const Point<3> &a,
                                 const Point<3> &b,
                                 const Point<3> &c,
                                 const Point<3> &d,
                                 const double    sign) {
              const double w =
                sign * std::abs((b - a) * cross_product_3d(c - a, d - a)) / 6;
              part += w;
              first += w * 0.25 * (a + b + c + d);
            };
            const auto triangle =
              [](const Point<3> &a, const Point<3> &b, const Point<3> &c) {
                return 0.5 * cross_product_3d(b - a, c - a).norm();
              };
            if (n_in == 4)
              {
                add(x[0], x[1], x[2], x[3], 1);
                volume += part;
                moment += first;
                momentum += part * tet_u;
                return;
              }
            if (n_in == 1 || n_in == 3)
              {
                // the corner alone on its side and the three crossings
                const unsigned int c = n_in == 1 ? in[0] : out[0];
                Point<3>           p[3];
                for (unsigned int k = 0, j = 0; k < 4; ++k)
                  if (k != c)
                    p[j++] = n_in == 1 ? crossing(c, k) : crossing(k, c);
                if (n_in == 3)
                  add(x[0], x[1], x[2], x[3], 1);
                add(x[c], p[0], p[1], p[2], n_in == 1 ? 1 : -1);
                length += triangle(p[0], p[1], p[2]);
              }
            else
              {
                // a prism: the inside corners a, b and the crossings of
                // their edges to the outside corners c, d
                const unsigned int a = in[0], b = in[1], c = out[0], d = out[1];
                const Point<3>     ac = crossing(a, c), ad = crossing(a, d),
                               bc = crossing(b, c), bd = crossing(b, d);
                add(x[a], ac, ad, x[b], 1);
                add(ac, ad, x[b], bc, 1);
                add(ad, x[b], bc, bd, 1);
                length += triangle(ac, ad, bd) + triangle(ac, bd, bc);
              }
            volume += part;
            moment += first;
            if (part > 0)
              momentum += part * velocity_at(Point<3>(first / part));
          }
      }

      /**
       * 3D subcube with corners @p x (lexicographic: bit 0 x, bit 1 y,
       * bit 2 z), values @p v and velocities @p u: the six tetrahedra
       * around its diagonal 0-7 (Kuhn), phi linear in each.
       */
      void
      add_subcube(const Point<dim> (&x)[8],
                  const double (&v)[8],
                  const Tensor<1, dim> (&u)[8])
      {
        bool any = false;
        for (unsigned int k = 0; k < 8; ++k)
          any |= v[k] > 0.5;
        if (!any)
          return;
        static const unsigned int tets[6][4] = {{0, 1, 3, 7},
                                                {0, 3, 2, 7},
                                                {0, 2, 6, 7},
                                                {0, 6, 4, 7},
                                                {0, 4, 5, 7},
                                                {0, 5, 1, 7}};
        for (const auto &t : tets)
          {
            Point<dim>     tx[4];
            double         tv[4];
            Tensor<1, dim> tu[4];
            for (unsigned int k = 0; k < 4; ++k)
              {
                tx[k] = x[t[k]];
                tv[k] = v[t[k]];
                tu[k] = u[t[k]];
              }
            add_tetrahedron(tx, tv, tu);
          }
      }
    };
  } // namespace



  template <int dim>
  SharpPhase<dim>
  sharp_phase(const Mapping<dim>                               &mapping,
              const FE_Q<dim>                                  &fe,
              const DoFHandler<dim>                            &dof,
              const LinearAlgebra::distributed::Vector<double> &phi,
              const DoFHandler<dim>                            *velocity_dofs,
              const LinearAlgebra::distributed::Vector<double> *velocity,
              const Tensor<1, dim>                             &up)
  {
    const unsigned int             m      = 4 * fe.degree;
    const Quadrature<dim>          points = unit_lattice<dim>(m);
    FEValues<dim>                  fe_values(mapping,
                            fe,
                            points,
                            update_values | update_quadrature_points);
    std::unique_ptr<FEValues<dim>> u_values;
    if (velocity)
      u_values = std::make_unique<FEValues<dim>>(mapping,
                                                 velocity_dofs->get_fe(),
                                                 points,
                                                 update_values);
    std::vector<double>         values(points.size());
    std::vector<Tensor<1, dim>> u(points.size());
    SharpPhaseSums<dim>         sums;
    sums.up = up;
    const FEValuesExtractors::Vector all_components(0);
    for (const auto &cell : dof.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(phi, values);
          if (*std::max_element(values.begin(), values.end()) <= 0.5)
            continue;
          if (velocity)
            {
              const typename DoFHandler<dim>::active_cell_iterator u_cell(
                &dof.get_triangulation(),
                cell->level(),
                cell->index(),
                velocity_dofs);
              u_values->reinit(u_cell);
              (*u_values)[all_components].get_function_values(*velocity, u);
            }
          const unsigned int n_sub = Utilities::pow(m, dim);
          for (unsigned int s = 0; s < n_sub; ++s)
            {
              // the subcell's lowest lattice corner
              unsigned int base = 0, stride = 1, r = s;
              for (int d = 0; d < dim; ++d, r /= m, stride *= m + 1)
                base += (r % m) * stride;
              if constexpr (dim == 2)
                {
                  const unsigned int c[4] = {base,
                                             base + 1,
                                             base + m + 2,
                                             base + m + 1};
                  Point<dim>         x[4];
                  double             v[4];
                  Tensor<1, dim>     w[4];
                  for (unsigned int k = 0; k < 4; ++k)
                    {
                      x[k] = fe_values.quadrature_point(c[k]);
                      v[k] = values[c[k]];
                      w[k] = u[c[k]];
                    }
                  sums.add_subsquare(x, v, w);
                }
              else
                {
                  Point<dim>     x[8];
                  double         v[8];
                  Tensor<1, dim> w[8];
                  for (unsigned int k = 0; k < 8; ++k)
                    {
                      const unsigned int c = base + (k & 1) +
                                             ((k >> 1) & 1) * (m + 1) +
                                             ((k >> 2) & 1) * (m + 1) * (m + 1);
                      x[k] = fe_values.quadrature_point(c);
                      v[k] = values[c];
                      w[k] = u[c];
                    }
                  sums.add_subcube(x, v, w);
                }
            }
        }
    const MPI_Comm  comm = phi.get_mpi_communicator();
    SharpPhase<dim> result;
    result.volume                 = Utilities::MPI::sum(sums.volume, comm);
    result.length                 = Utilities::MPI::sum(sums.length, comm);
    result.lowest                 = Utilities::MPI::min(sums.lowest, comm);
    result.highest                = Utilities::MPI::max(sums.highest, comm);
    const Tensor<1, dim> moment   = Utilities::MPI::sum(sums.moment, comm);
    const Tensor<1, dim> momentum = Utilities::MPI::sum(sums.momentum, comm);
    if (result.volume > 0)
      {
        result.centroid = Point<dim>(moment / result.volume);
        result.velocity = momentum / result.volume;
      }
    return result;
  }



  namespace
  {
    /// int F(phi(x), x) dx over the locally owned cells by @p quadrature,
    /// summed over the ranks.
    template <int dim, typename Integrand>
    double
    integrate_phi(const Mapping<dim>                               &mapping,
                  const FE_Q<dim>                                  &fe,
                  const DoFHandler<dim>                            &dof,
                  const LinearAlgebra::distributed::Vector<double> &phi,
                  const Quadrature<dim>                            &quadrature,
                  const Integrand                                  &integrand)
    {
      FEValues<dim>       fe_values(mapping,
                              fe,
                              quadrature,
                              update_values | update_quadrature_points |
                                update_JxW_values);
      std::vector<double> values(quadrature.size());
      double              sum = 0;
      for (const auto &cell : dof.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_values.get_function_values(phi, values);
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              sum += integrand(values[q], fe_values.quadrature_point(q)) *
                     fe_values.JxW(q);
          }
      return Utilities::MPI::sum(sum, phi.get_mpi_communicator());
    }
  } // namespace



  template <int dim>
  double
  sharp_shape_error(const Mapping<dim>                               &mapping,
                    const FE_Q<dim>                                  &fe,
                    const DoFHandler<dim>                            &dof,
                    const LinearAlgebra::distributed::Vector<double> &phi,
                    const Function<dim>                              &d)
  {
    return integrate_phi(mapping,
                         fe,
                         dof,
                         phi,
                         QIterated<dim>(QMidpoint<1>(), 6),
                         [&](const double value, const Point<dim> &x) {
                           return (value > 0.5) != (d.value(x) < 0) ? 1. : 0.;
                         });
  }



  template <int dim>
  double
  weighted_volume(const Mapping<dim>                               &mapping,
                  const FE_Q<dim>                                  &fe,
                  const DoFHandler<dim>                            &dof,
                  const LinearAlgebra::distributed::Vector<double> &phi,
                  const Function<dim>                              &w)
  {
    return integrate_phi(mapping,
                         fe,
                         dof,
                         phi,
                         QGauss<dim>(fe.degree + 2),
                         [&](const double value, const Point<dim> &x) {
                           return value * w.value(x);
                         });
  }



  template LevelSetStatistics
  volume_statistics<2, 1>(const MatrixFree<2, double> &,
                          const LinearAlgebra::distributed::Vector<double> &,
                          const double);
  template LevelSetStatistics
  volume_statistics<2, 2>(const MatrixFree<2, double> &,
                          const LinearAlgebra::distributed::Vector<double> &,
                          const double);
  template LevelSetStatistics
  volume_statistics<3, 1>(const MatrixFree<3, double> &,
                          const LinearAlgebra::distributed::Vector<double> &,
                          const double);
  template LevelSetStatistics
  volume_statistics<3, 2>(const MatrixFree<3, double> &,
                          const LinearAlgebra::distributed::Vector<double> &,
                          const double);
  template SharpPhase<2>
  sharp_phase<2>(const Mapping<2> &,
                 const FE_Q<2> &,
                 const DoFHandler<2> &,
                 const LinearAlgebra::distributed::Vector<double> &,
                 const DoFHandler<2> *,
                 const LinearAlgebra::distributed::Vector<double> *,
                 const Tensor<1, 2> &);
  template SharpPhase<3>
  sharp_phase<3>(const Mapping<3> &,
                 const FE_Q<3> &,
                 const DoFHandler<3> &,
                 const LinearAlgebra::distributed::Vector<double> &,
                 const DoFHandler<3> *,
                 const LinearAlgebra::distributed::Vector<double> *,
                 const Tensor<1, 3> &);
  template double
  sharp_shape_error<2>(const Mapping<2> &,
                       const FE_Q<2> &,
                       const DoFHandler<2> &,
                       const LinearAlgebra::distributed::Vector<double> &,
                       const Function<2> &);
  template double
  sharp_shape_error<3>(const Mapping<3> &,
                       const FE_Q<3> &,
                       const DoFHandler<3> &,
                       const LinearAlgebra::distributed::Vector<double> &,
                       const Function<3> &);
  template double
  weighted_volume<2>(const Mapping<2> &,
                     const FE_Q<2> &,
                     const DoFHandler<2> &,
                     const LinearAlgebra::distributed::Vector<double> &,
                     const Function<2> &);
  template double
  weighted_volume<3>(const Mapping<3> &,
                     const FE_Q<3> &,
                     const DoFHandler<3> &,
                     const LinearAlgebra::distributed::Vector<double> &,
                     const Function<3> &);
} // namespace MeltDEM::LevelSet

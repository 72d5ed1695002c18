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



  template <int dim>
  std::tuple<double, double, double, double>
  sharp_phase_area_and_length(
    const Mapping<dim>                               &mapping,
    const FE_Q<dim>                                  &fe,
    const DoFHandler<dim>                            &dof,
    const LinearAlgebra::distributed::Vector<double> &phi)
  {
    const unsigned int      m = 4 * fe.degree;
    std::vector<Point<dim>> unit;
    for (unsigned int j = 0; j <= m; ++j)
      for (unsigned int i = 0; i <= m; ++i)
        unit.emplace_back(double(i) / m, double(j) / m);
    const Quadrature<dim> points(unit);
    FEValues<dim>         fe_values(mapping,
                            fe,
                            points,
                            update_values | update_quadrature_points);
    std::vector<double>   values(points.size());
    double                area = 0, length = 0;
    double lowest = std::numeric_limits<double>::max(), highest = -lowest;
    for (const auto &cell : dof.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(phi, values);
          for (unsigned int j = 0; j < m; ++j)
            for (unsigned int i = 0; i < m; ++i)
              {
                // corners counter-clockwise
                const unsigned int      c[4] = {j * (m + 1) + i,
                                                j * (m + 1) + i + 1,
                                                (j + 1) * (m + 1) + i + 1,
                                                (j + 1) * (m + 1) + i};
                std::vector<Point<dim>> polygon;
                Point<dim>              crossing[4];
                bool                    crosses[4], inside[4];
                for (unsigned int k = 0; k < 4; ++k)
                  inside[k] = values[c[k]] > 0.5;
                for (unsigned int k = 0; k < 4; ++k)
                  {
                    const unsigned int a = c[k], b = c[(k + 1) % 4];
                    const Point<dim>  &pa = fe_values.quadrature_point(a);
                    const Point<dim>  &pb = fe_values.quadrature_point(b);
                    if (inside[k])
                      polygon.push_back(pa);
                    crosses[k] = inside[k] != inside[(k + 1) % 4];
                    if (crosses[k])
                      {
                        const double w =
                          (0.5 - values[a]) / (values[b] - values[a]);
                        crossing[k] = pa + w * (pb - pa);
                        polygon.push_back(crossing[k]);
                        lowest  = std::min(lowest, crossing[k][dim - 1]);
                        highest = std::max(highest, crossing[k][dim - 1]);
                      }
                  }
                // shoelace
                for (unsigned int k = 0; k < polygon.size(); ++k)
                  {
                    const Point<dim> &p0 = polygon[k];
                    const Point<dim> &p1 = polygon[(k + 1) % polygon.size()];
                    area += 0.5 * (p0[0] * p1[1] - p1[0] * p0[1]);
                  }
                // segments: around each inside corner whose two edges
                // both cross (the saddle: two segments)
                unsigned int n_crossings = 0;
                for (unsigned int k = 0; k < 4; ++k)
                  n_crossings += crosses[k];
                if (n_crossings == 2)
                  {
                    Point<dim> ends[2];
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
        }
    const MPI_Comm comm = phi.get_mpi_communicator();
    return {Utilities::MPI::sum(area, comm),
            Utilities::MPI::sum(length, comm),
            Utilities::MPI::min(lowest, comm),
            Utilities::MPI::max(highest, comm)};
  }



  template <int dim>
  double
  sharp_shape_error(const Mapping<dim>                               &mapping,
                    const FE_Q<dim>                                  &fe,
                    const DoFHandler<dim>                            &dof,
                    const LinearAlgebra::distributed::Vector<double> &phi,
                    const Function<dim>                              &d)
  {
    const QIterated<dim> quadrature(QMidpoint<1>(), 6);
    FEValues<dim>        fe_values(mapping,
                            fe,
                            quadrature,
                            update_values | update_quadrature_points |
                              update_JxW_values);
    std::vector<double>  values(quadrature.size());
    double               error = 0;
    for (const auto &cell : dof.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(phi, values);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const bool inside_h = values[q] > 0.5;
              const bool inside   = d.value(fe_values.quadrature_point(q)) < 0;
              if (inside_h != inside)
                error += fe_values.JxW(q);
            }
        }
    return Utilities::MPI::sum(error, phi.get_mpi_communicator());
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
  template std::tuple<double, double, double, double>
  sharp_phase_area_and_length<2>(
    const Mapping<2> &,
    const FE_Q<2> &,
    const DoFHandler<2> &,
    const LinearAlgebra::distributed::Vector<double> &);
  template std::tuple<double, double, double, double>
  sharp_phase_area_and_length<3>(
    const Mapping<3> &,
    const FE_Q<3> &,
    const DoFHandler<3> &,
    const LinearAlgebra::distributed::Vector<double> &);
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
} // namespace MeltDEM::LevelSet

#include <meltdem/core/exceptions.h>

#include "flow_postprocessors.h"

#include <deal.II/base/quadrature.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/vector.h>
#include <deal.II/matrix_free/fe_evaluation.h>

namespace MeltDEM::Flow::Postprocessors
{
  namespace
  {
    template <int dim, int degree>
    using UEvaluation = FEEvaluation<dim, degree, degree + 1, dim, double>;
  }

  template <int dim, int degree>
  double
  max_velocity(const FlowDiscretization<dim, degree> &discretization,
               const DistributedVector<double>       &velocity)
  {
    using D = FlowDiscretization<dim, degree>;
    UEvaluation<dim, degree>        u(discretization.mf, D::u_plain);
    double                          m     = 0;
    const DistributedVector<double> plain = discretization.plain_copy(velocity);
    for (unsigned int cell = 0; cell < discretization.mf.n_cell_batches();
         ++cell)
      {
        u.reinit(cell);
        u.gather_evaluate(plain, EvaluationFlags::values);
        for (unsigned int q = 0; q < u.n_q_points; ++q)
          {
            const auto v = u.get_value(q).norm();
            for (unsigned int l = 0;
                 l < discretization.mf.n_active_entries_per_cell_batch(cell);
                 ++l)
              m = std::max(m, v[l]);
          }
      }
    return Utilities::MPI::max(m, discretization.mesh.get_communicator());
  }



  template <int dim, int degree>
  FlowStatistics
  statistics(const FlowDiscretization<dim, degree> &discretization,
             const CellCoefficients<dim, double>   &coefficients,
             const DistributedVector<double>       &velocity,
             const double                           time)
  {
    using D = FlowDiscretization<dim, degree>;
    UEvaluation<dim, degree> u(discretization.mf, D::u_plain);
    double energy = 0, dissipation = 0, divergence = 0, max_u = 0, power = 0;
    const bool                      with_force = coefficients.force.size(0) > 0;
    double                          integral_u[dim + 1] = {}; // int u, |Omega|
    const DistributedVector<double> plain = discretization.plain_copy(velocity);
    for (unsigned int cell = 0; cell < discretization.mf.n_cell_batches();
         ++cell)
      {
        u.reinit(cell);
        u.gather_evaluate(plain,
                          EvaluationFlags::values | EvaluationFlags::gradients);
        for (unsigned int q = 0; q < u.n_q_points; ++q)
          {
            const auto u2  = u.get_value(q).norm_square();
            const auto e   = coefficients.rho(cell, q) * u2 * u.JxW(q);
            const auto eps = u.get_symmetric_gradient(q);
            const auto w   = 2. * coefficients.mu(cell, q) *
                           scalar_product(eps, eps) * u.JxW(q);
            const auto d  = u.get_divergence(q);
            const auto g  = d * d * u.JxW(q);
            const auto uq = u.get_value(q);
            const auto p  = with_force ?
                              (coefficients.force(cell, q) * uq) * u.JxW(q) :
                              VectorizedArray<double>(0.);
            for (unsigned int l = 0;
                 l < discretization.mf.n_active_entries_per_cell_batch(cell);
                 ++l)
              {
                for (int c = 0; c < dim; ++c)
                  integral_u[c] += uq[c][l] * u.JxW(q)[l];
                integral_u[dim] += u.JxW(q)[l];
                energy += e[l];
                dissipation += w[l];
                divergence += g[l];
                power += p[l];
                max_u = std::max(max_u, u2[l]);
              }
          }
      }
    const MPI_Comm comm = discretization.mesh.get_communicator();
    FlowStatistics s;
    s.time                = time;
    s.kinetic_energy      = 0.5 * Utilities::MPI::sum(energy, comm);
    s.viscous_dissipation = Utilities::MPI::sum(dissipation, comm);
    s.force_power         = Utilities::MPI::sum(power, comm);
    s.divergence_l2       = std::sqrt(Utilities::MPI::sum(divergence, comm));
    s.max_velocity        = std::sqrt(Utilities::MPI::max(max_u, comm));
    double total_u[dim + 1];
    Utilities::MPI::sum(integral_u, comm, total_u);
    for (int c = 0; c < dim; ++c)
      s.mean_velocity[c] = total_u[c] / total_u[dim];
    return s;
  }



  template <int dim, int degree>
  double
  pressure_at(const FlowDiscretization<dim, degree> &discretization,
              const DistributedVector<double>       &pressure,
              const Point<dim>                      &x)
  {
    double value = 0, found = 0;
    try
      {
        const auto cell_and_point =
          GridTools::find_active_cell_around_point(discretization.mapping,
                                                   discretization.dof_p,
                                                   x);
        // on a distributed mesh the search may end in an artificial
        // region and return no cell
        if (cell_and_point.first.state() == IteratorState::valid &&
            cell_and_point.first->is_locally_owned())
          {
            const Quadrature<dim> q(
              GeometryInfo<dim>::project_to_unit_cell(cell_and_point.second));
            FEValues<dim> fe_values(discretization.mapping,
                                    discretization.fe_p,
                                    q,
                                    update_values);
            fe_values.reinit(cell_and_point.first);
            std::vector<double> v(1);
            fe_values.get_function_values(pressure, v);
            value = v[0];
            found = 1;
          }
      }
    catch (...)
      {
      }
    found = Utilities::MPI::sum(found, discretization.mesh.get_communicator());
    check_input(found > 0,
                "pressure point",
                "(" + to_string(x[0]) + ", ...) is not inside the mesh",
                "a point inside the domain");
    return Utilities::MPI::sum(value, discretization.mesh.get_communicator()) /
           found;
  }



  template <int dim, int degree>
  Tensor<1, dim>
  boundary_force(const FlowDiscretization<dim, degree>  &discretization,
                 const SaddlePointOperator<dim, degree> &op,
                 const BlockVector                      &solution,
                 const types::boundary_id                id)
  {
    using D = FlowDiscretization<dim, degree>;
    // residual of every velocity DoF at the solution
    BlockVector s(2), r(2);
    discretization.mf.initialize_dof_vector(s.block(0), D::u_plain);
    discretization.mf.initialize_dof_vector(s.block(1), D::p_index);
    s.collect_sizes();
    r.reinit(s);
    s.block(0).copy_locally_owned_data_from(solution.block(0));
    s.block(1).copy_locally_owned_data_from(solution.block(1));
    op.apply_system(r, s, D::u_plain);
    DistributedVector<double> load;
    op.assemble_load(load, D::u_plain);
    r.block(0) -= load;

    // the boundary's DoFs, by component
    const std::vector<IndexSet> on_boundary = [&] {
      std::vector<IndexSet> sets;
      for (int d = 0; d < dim; ++d)
        {
          ComponentMask mask(dim, false);
          mask.set(d, true);
          sets.push_back(
            DoFTools::extract_boundary_dofs(discretization.dof_u, mask, {id}));
        }
      return sets;
    }();
    Tensor<1, dim> force;
    for (int d = 0; d < dim; ++d)
      for (const auto i : on_boundary[d])
        if (r.block(0).locally_owned_elements().is_element(i))
          force[d] -= r.block(0)[i];
    return Utilities::MPI::sum(force, discretization.mesh.get_communicator());
  }



  template <int dim, int degree>
  void
  remove_mean_pressure(const FlowDiscretization<dim, degree> &discretization,
                       DistributedVector<double>             &p)
  {
    using D = FlowDiscretization<dim, degree>;
    p.update_ghost_values();
    FEEvaluation<dim, degree - 1, degree + 1, 1, double> phi(discretization.mf,
                                                             D::p_index);
    double integral = 0, volume = 0;
    for (unsigned int cell = 0; cell < discretization.mf.n_cell_batches();
         ++cell)
      {
        phi.reinit(cell);
        phi.gather_evaluate(p, EvaluationFlags::values);
        for (unsigned int q = 0; q < phi.n_q_points; ++q)
          for (unsigned int v = 0;
               v < discretization.mf.n_active_entries_per_cell_batch(cell);
               ++v)
            {
              integral += phi.get_value(q)[v] * phi.JxW(q)[v];
              volume += phi.JxW(q)[v];
            }
      }
    integral =
      Utilities::MPI::sum(integral, discretization.mesh.get_communicator());
    volume =
      Utilities::MPI::sum(volume, discretization.mesh.get_communicator());
    p.zero_out_ghost_values();
    p.add(-integral / volume);
  }



  template double
  max_velocity(const FlowDiscretization<2, 2> &,
               const DistributedVector<double> &);
  template FlowStatistics
  statistics(const FlowDiscretization<2, 2> &,
             const CellCoefficients<2, double> &,
             const DistributedVector<double> &,
             const double);
  template double
  pressure_at(const FlowDiscretization<2, 2> &,
              const DistributedVector<double> &,
              const Point<2> &);
  template Tensor<1, 2>
  boundary_force(const FlowDiscretization<2, 2> &,
                 const SaddlePointOperator<2, 2> &,
                 const BlockVector &,
                 const types::boundary_id);
  template void
  remove_mean_pressure(const FlowDiscretization<2, 2> &,
                       DistributedVector<double> &);
  template double
  max_velocity(const FlowDiscretization<2, 3> &,
               const DistributedVector<double> &);
  template FlowStatistics
  statistics(const FlowDiscretization<2, 3> &,
             const CellCoefficients<2, double> &,
             const DistributedVector<double> &,
             const double);
  template double
  pressure_at(const FlowDiscretization<2, 3> &,
              const DistributedVector<double> &,
              const Point<2> &);
  template Tensor<1, 2>
  boundary_force(const FlowDiscretization<2, 3> &,
                 const SaddlePointOperator<2, 3> &,
                 const BlockVector &,
                 const types::boundary_id);
  template void
  remove_mean_pressure(const FlowDiscretization<2, 3> &,
                       DistributedVector<double> &);
  template double
  max_velocity(const FlowDiscretization<3, 2> &,
               const DistributedVector<double> &);
  template FlowStatistics
  statistics(const FlowDiscretization<3, 2> &,
             const CellCoefficients<3, double> &,
             const DistributedVector<double> &,
             const double);
  template double
  pressure_at(const FlowDiscretization<3, 2> &,
              const DistributedVector<double> &,
              const Point<3> &);
  template Tensor<1, 3>
  boundary_force(const FlowDiscretization<3, 2> &,
                 const SaddlePointOperator<3, 2> &,
                 const BlockVector &,
                 const types::boundary_id);
  template void
  remove_mean_pressure(const FlowDiscretization<3, 2> &,
                       DistributedVector<double> &);
  template double
  max_velocity(const FlowDiscretization<3, 3> &,
               const DistributedVector<double> &);
  template FlowStatistics
  statistics(const FlowDiscretization<3, 3> &,
             const CellCoefficients<3, double> &,
             const DistributedVector<double> &,
             const double);
  template double
  pressure_at(const FlowDiscretization<3, 3> &,
              const DistributedVector<double> &,
              const Point<3> &);
  template Tensor<1, 3>
  boundary_force(const FlowDiscretization<3, 3> &,
                 const SaddlePointOperator<3, 3> &,
                 const BlockVector &,
                 const types::boundary_id);
  template void
  remove_mean_pressure(const FlowDiscretization<3, 3> &,
                       DistributedVector<double> &);
} // namespace MeltDEM::Flow::Postprocessors

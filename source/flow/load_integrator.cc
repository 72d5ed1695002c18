#include <meltdem/core/mpi_utilities.h>

#include "load_integrator.h"

#include <deal.II/lac/vector.h>
#include <deal.II/matrix_free/fe_evaluation.h>

#include "point_kernels.h"

namespace MeltDEM::Flow
{
  template <int dim>
  PartialLoad<dim> &
  PartialLoad<dim>::operator+=(const PartialLoad &other)
  {
    penalty_force += other.penalty_force;
    penalty_torque += other.penalty_torque;
    displaced_force += other.displaced_force;
    displaced_torque += other.displaced_torque;
    mask_volume += other.mask_volume;
    fluid_mass += other.fluid_mass;
    momentum += other.momentum;
    angular_momentum += other.angular_momentum;
    return *this;
  }



  template <int dim>
  double
  PartialLoad<dim>::volume_scale() const
  {
    const double r = radius;
    const double volume =
      dim == 2 ? numbers::PI * r * r : 4. / 3. * numbers::PI * r * r * r;
    return mask_volume > 0 ? volume / mask_volume : 0.;
  }



  template <int dim>
  RigidBodyLoad<dim>
  PartialLoad<dim>::complete() const
  {
    const double       scale = volume_scale();
    RigidBodyLoad<dim> load;
    load.force  = penalty_force + scale * displaced_force;
    load.torque = penalty_torque + scale * displaced_torque;
    return load;
  }



  template <int dim>
  std::vector<RigidBodyLoad<dim>>
  complete_on_all_ranks(const std::vector<PartialLoad<dim>> &partial,
                        const MPI_Comm                       comm)
  {
    constexpr unsigned int per = 2 * dim + 2 * axial_dim<dim> + 1;
    std::vector<double>    sums(per * partial.size());
    for (unsigned int i = 0; i < partial.size(); ++i)
      {
        double *s = &sums[per * i];
        for (int d = 0; d < dim; ++d)
          {
            s[d]       = partial[i].penalty_force[d];
            s[dim + d] = partial[i].displaced_force[d];
          }
        for (int d = 0; d < axial_dim<dim>; ++d)
          {
            s[2 * dim + d]                  = partial[i].penalty_torque[d];
            s[2 * dim + axial_dim<dim> + d] = partial[i].displaced_torque[d];
          }
        s[per - 1] = partial[i].mask_volume;
      }
    if (Utilities::MPI::n_mpi_processes(comm) > 1)
      sum_over_ranks(sums, comm);
    std::vector<RigidBodyLoad<dim>> loads(partial.size());
    for (unsigned int i = 0; i < partial.size(); ++i)
      {
        const double    *s = &sums[per * i];
        PartialLoad<dim> total;
        total.radius = partial[i].radius;
        for (int d = 0; d < dim; ++d)
          {
            total.penalty_force[d]   = s[d];
            total.displaced_force[d] = s[dim + d];
          }
        for (int d = 0; d < axial_dim<dim>; ++d)
          {
            total.penalty_torque[d]   = s[2 * dim + d];
            total.displaced_torque[d] = s[2 * dim + axial_dim<dim> + d];
          }
        total.mask_volume = s[per - 1];
        loads[i]          = total.complete();
      }
    return loads;
  }



  template <int dim, int degree>
  LoadIntegrator<dim, degree>::LoadIntegrator(
    const FlowDiscretization<dim, degree> &discretization,
    const CellCoefficients<dim, double>   &coefficients,
    const ObstacleSet<dim>                &obstacles,
    const double                           penalty,
    const Function<dim>                   *body_force)
    : discretization(discretization)
    , coefficients(coefficients)
    , obstacles(obstacles)
    , penalty(penalty)
    , body_force(body_force)
  {
  }



  template <int dim, int degree>
  std::vector<PartialLoad<dim>>
  LoadIntegrator<dim, degree>::partial_loads(
    const DistributedVector<double> &velocity) const
  {
    using Discretization                 = FlowDiscretization<dim, degree>;
    const auto                   &states = obstacles.states();
    std::vector<PartialLoad<dim>> loads(states.size());
    for (unsigned int i = 0; i < states.size(); ++i)
      {
        loads[i].id     = states[i].id;
        loads[i].radius = states[i].radius;
      }
    // the copy exchanges ghost values with the neighbouring ranks: every
    // rank makes it, also one whose cells no obstacle reaches
    const DistributedVector<double> plain = discretization.plain_copy(velocity);
    if (states.empty())
      return loads;
    FEEvaluation<dim, degree, degree + 1, dim, double> u(
      discretization.mf,
      Discretization::u_plain);
    std::vector<unsigned int> near;
    dealii::Vector<double>    body_value(dim);
    for (unsigned int cell = 0; cell < discretization.mf.n_cell_batches();
         ++cell)
      {
        u.reinit(cell);
        u.gather_evaluate(plain, EvaluationFlags::values);
        for (unsigned int v = 0;
             v < discretization.mf.n_active_entries_per_cell_batch(cell);
             ++v)
          {
            obstacles.candidates(Kernels::lane_box<dim>(u, v), near);
            for (const unsigned int i : near)
              for (unsigned int q = 0; q < u.n_q_points; ++q)
                {
                  // the solids' motion is prescribed: no load of their own
                  if (obstacles.is_solid(i))
                    break;
                  const Point<dim> x   = Kernels::lane_point<dim>(u, q, v);
                  const double     chi = obstacles.indicator(i, x);
                  if (chi == 0)
                    continue;
                  Tensor<1, dim> uq, body;
                  for (int d = 0; d < dim; ++d)
                    uq[d] = u.get_value(q)[d][v];
                  // the body force on the fluid the obstacle displaces
                  // (buoyancy; surface tension where it crosses an
                  // interface), which the pressure there balances
                  if (coefficients.force.size(0) > 0)
                    for (int d = 0; d < dim; ++d)
                      body[d] = coefficients.force(cell, q)[d][v];
                  if (body_force)
                    {
                      body_force->vector_value(x, body_value);
                      for (int d = 0; d < dim; ++d)
                        body[d] += body_value[d];
                    }
                  const Tensor<1, dim> f =
                    coefficients.rho(cell, q)[v] * chi / penalty *
                    (uq - states[i].velocity_at(x)) * u.JxW(q)[v];
                  const Tensor<1, dim> b = chi * body * u.JxW(q)[v];
                  loads[i].penalty_force += f;
                  loads[i].displaced_force -= b;
                  loads[i].mask_volume += chi * u.JxW(q)[v];
                  loads[i].fluid_mass +=
                    coefficients.rho(cell, q)[v] * chi * u.JxW(q)[v];
                  const Tensor<1, dim> m =
                    coefficients.rho(cell, q)[v] * chi * uq * u.JxW(q)[v];
                  loads[i].momentum += m;
                  const Tensor<1, dim> r = x - states[i].centre;
                  if constexpr (dim == 2)
                    {
                      loads[i].penalty_torque[0] += r[0] * f[1] - r[1] * f[0];
                      loads[i].displaced_torque[0] -= r[0] * b[1] - r[1] * b[0];
                      loads[i].angular_momentum[0] += r[0] * m[1] - r[1] * m[0];
                    }
                  else
                    {
                      loads[i].penalty_torque += cross_product_3d(r, f);
                      loads[i].displaced_torque -= cross_product_3d(r, b);
                      loads[i].angular_momentum += cross_product_3d(r, m);
                    }
                }
          }
      }
    return loads;
  }



  template struct PartialLoad<2>;
  template struct PartialLoad<3>;
  template std::vector<RigidBodyLoad<2>>
  complete_on_all_ranks(const std::vector<PartialLoad<2>> &, const MPI_Comm);
  template std::vector<RigidBodyLoad<3>>
  complete_on_all_ranks(const std::vector<PartialLoad<3>> &, const MPI_Comm);
  template class LoadIntegrator<2, 2>;
  template class LoadIntegrator<2, 3>;
  template class LoadIntegrator<3, 2>;
  template class LoadIntegrator<3, 3>;
} // namespace MeltDEM::Flow

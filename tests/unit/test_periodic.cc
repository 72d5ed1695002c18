// Periodic boundaries: contacts across the faces equal a minimum-image
// oracle, and momentum is conserved.
#include <meltdem/dem/time_step.h>

#include <set>

#include "dem_test_helpers.h"
#include <catch2/catch.hpp>

using namespace MeltDEM;
using namespace MeltDEM::Testing;

namespace
{
  template <int dim>
  std::set<std::pair<ParticleId, ParticleId>>
  listed_contacts(const DEMSolver<dim> &solver)
  {
    const auto &p    = solver.particles();
    const auto &list = solver.contact_detection().pairs();
    std::set<std::pair<ParticleId, ParticleId>> pairs;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      for (unsigned int k = list.offsets[i]; k < list.offsets[i + 1]; ++k)
        {
          const unsigned int j     = list.partners[k];
          const double       reach = p.radius[i] + p.radius[j];
          if ((p.position[j] - p.position[i]).norm_square() < reach * reach)
            pairs.emplace(std::min(p.id[i], p.id[j]),
                          std::max(p.id[i], p.id[j]));
        }
    return pairs;
  }

  template <int dim>
  std::set<std::pair<ParticleId, ParticleId>>
  minimum_image_contacts(const ParticleStore<dim>  &p,
                         const DomainGeometry<dim> &domain)
  {
    std::set<std::pair<ParticleId, ParticleId>> pairs;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      for (unsigned int j = i + 1; j < p.n_owned(); ++j)
        {
          Tensor<1, dim> d = p.position[j] - p.position[i];
          for (int c = 0; c < dim; ++c)
            if (domain.periodic[c])
              d[c] -= domain.length(c) * std::round(d[c] / domain.length(c));
          const double reach = p.radius[i] + p.radius[j];
          if (d.norm_square() < reach * reach)
            pairs.emplace(std::min(p.id[i], p.id[j]),
                          std::max(p.id[i], p.id[j]));
        }
    return pairs;
  }

  template <int dim>
  void
  periodic_box()
  {
    const auto properties =
      single_material(1e7,
                      0.3,
                      2500,
                      pair_data(0.5, 0.5, 1e-3),
                      model_data(NormalForceModel::hertz,
                                 RollingResistanceModel::viscous));
    DEMSolverSettings<dim> settings;
    settings.use_domain = true;
    const double L      = dim == 3 ? 0.01 : 0.02;
    for (int d = 0; d < dim; ++d)
      {
        settings.domain.upper[d]    = L;
        settings.domain.periodic[d] = true;
      }
    settings.skin = 5e-5;
    DEMSolver<dim> solver(properties, settings, 0, MPI_COMM_SELF);
    add_random_particles(solver.particles(),
                         dim == 3 ? 300 : 150,
                         0.5e-3,
                         1e-3,
                         L,
                         0.5,
                         2500,
                         21);
    const double dt =
      0.1 * rayleigh_time_step(solver.particles(), properties, MPI_COMM_SELF);
    solver.initialize();
    const auto   before   = solver.statistics();
    unsigned int compared = 0, across = 0;
    for (int step = 1; step <= 3000; ++step)
      {
        solver.step(dt);
        if (step % 100 == 0)
          {
            const auto listed = listed_contacts(solver);
            const auto oracle =
              minimum_image_contacts(solver.particles(), settings.domain);
            CHECK(listed == oracle);
            compared += oracle.size();
            across += solver.particles().size() - solver.particles().n_owned();
          }
      }
    const auto after = solver.statistics();
    double     scale = 0;
    for (unsigned int i = 0; i < solver.particles().n_owned(); ++i)
      scale +=
        solver.particles().mass(i) * solver.particles().velocity[i].norm();
    INFO(dim << "D: " << compared << " contacts compared, " << across
             << " ghosts seen, kinetic energy "
             << before.translational_kinetic_energy << " -> "
             << after.translational_kinetic_energy);
    CHECK(compared > 500);
    CHECK(across > 100);
    CHECK(after.translational_kinetic_energy <
          0.9 * before.translational_kinetic_energy);
    CHECK((after.linear_momentum - before.linear_momentum).norm() <
          1e-13 * scale);
    CHECK(after.n_particles == before.n_particles);
  }
} // namespace



TEST_CASE(
  "Periodic boundaries: contacts across the faces equal the minimum-image "
  "oracle and momentum is conserved",
  "[dem][periodic]")
{
  periodic_box<3>();
  periodic_box<2>();
}



TEST_CASE(
  "A periodic direction shorter than two interaction cutoffs is refused",
  "[dem][periodic]")
{
  const auto properties = single_material(1e7, 0.3, 2500, pair_data(0.5, 0.5));
  DEMSolverSettings<3> settings;
  settings.use_domain         = true;
  settings.domain.upper       = Point<3>(0.003, 0.01, 0.01);
  settings.domain.periodic[0] = true;
  DEMSolver<3> solver(properties, settings, 0, MPI_COMM_SELF);
  solver.particles().add(0, Point<3>(0.001, 0.005, 0.005), 1e-3, 2500, 0);
  CHECK_THROWS_WITH(solver.initialize(),
                    Catch::Contains("touch its own image"));
}

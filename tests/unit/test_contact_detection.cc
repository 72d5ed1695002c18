// The Verlet lists find exactly the contacts the O(N^2) oracle finds.
#include <meltdem/dem/brute_force_contacts.h>
#include <meltdem/dem/time_step.h>

#include "dem_test_helpers.h"
#include <catch2/catch.hpp>

using namespace MeltDEM;
using namespace MeltDEM::Testing;

namespace
{
  template <int dim>
  std::vector<std::pair<ParticleId, ParticleId>>
  listed_contacts(const DEMSolver<dim> &solver)
  {
    const auto &p    = solver.particles();
    const auto &list = solver.contact_detection().pairs();
    std::vector<std::pair<ParticleId, ParticleId>> pairs;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      for (unsigned int k = list.offsets[i]; k < list.offsets[i + 1]; ++k)
        {
          const unsigned int j     = list.partners[k];
          const double       reach = p.radius[i] + p.radius[j];
          if ((p.position[j] - p.position[i]).norm_square() < reach * reach)
            pairs.emplace_back(std::min(p.id[i], p.id[j]),
                               std::max(p.id[i], p.id[j]));
        }
    std::sort(pairs.begin(), pairs.end());
    return pairs;
  }

  template <int dim>
  std::vector<std::pair<ParticleId, unsigned int>>
  listed_wall_contacts(const DEMSolver<dim> &solver)
  {
    const auto                                      &p = solver.particles();
    std::vector<std::pair<ParticleId, unsigned int>> contacts;
    for (unsigned int w = 0; w < solver.walls().size(); ++w)
      for (const unsigned int i :
           solver.contact_detection().wall_lists()[w].particles)
        {
          Tensor<1, dim> normal;
          if (solver.walls()[w]->distance(p.position[i], normal) < p.radius[i])
            contacts.emplace_back(p.id[i], w);
        }
    std::sort(contacts.begin(), contacts.end());
    return contacts;
  }

  template <int dim>
  void
  compare_with_oracle(const double size_ratio)
  {
    const auto properties =
      single_material(1e7, 0.3, 2500, pair_data(0.5, 0.3));
    DEMSolverSettings<dim> settings;
    settings.gravity[dim - 1] = -9.81;
    settings.skin             = 0.05e-3;
    DEMSolver<dim> solver(properties, settings);
    // a dense cloud: many contacts form and break while the lists are reused
    const double r_max = 1e-3, L = dim == 3 ? 0.01 : 0.02;
    add_random_particles(solver.particles(),
                         dim == 3 ? 700 : 300,
                         r_max / size_ratio,
                         r_max,
                         L,
                         0.5,
                         2500,
                         11);
    solver.add_wall(std::make_unique<BoxWall<dim>>(
      Point<dim>(),
      L * Point<dim>::unit_vector(0) + L * Point<dim>::unit_vector(1) +
        (dim == 3 ? L * Point<dim>::unit_vector(dim - 1) : Point<dim>()),
      WallSide::inside,
      0));
    Tensor<1, dim> normal;
    normal[0] = 1;
    normal[1] = 1;
    solver.add_wall(std::make_unique<PlaneWall<dim>>(Point<dim>(),
                                                     normal,
                                                     0)); // a slanted floor
    const double dt =
      0.15 * rayleigh_time_step(solver.particles(), properties, MPI_COMM_SELF);
    solver.initialize();
    unsigned int checked = 0, compared = 0;
    for (int step = 1; step <= 4000; ++step)
      {
        solver.step(dt);
        if (step % 50 == 0)
          {
            const auto listed = listed_contacts(solver);
            CHECK(listed == brute_force_pairs(solver.particles()));
            const auto listed_walls = listed_wall_contacts(solver);
            CHECK(listed_walls == brute_force_wall_contacts(solver.particles(),
                                                            solver.walls()));
            compared += listed.size() + listed_walls.size();
            ++checked;
          }
      }
    INFO(dim << "D, size ratio " << size_ratio << ", "
             << solver.particles().n_owned()
             << " particles: " << solver.contact_detection().n_builds()
             << " list builds, " << compared << " contacts compared");
    CHECK(checked == 80);
    CHECK(compared > 1000);
    CHECK(solver.contact_detection().n_builds() > 10);
  }
} // namespace



TEST_CASE("Contact detection equals brute force on random polydisperse "
          "configurations",
          "[dem][detection]")
{
  compare_with_oracle<3>(5);
  compare_with_oracle<2>(5);
  compare_with_oracle<3>(10);
}

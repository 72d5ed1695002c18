// The rank-local obstacle exchange: the loads completed at the bodies'
// owners equal those of a flow that knows every body on every rank, with an
// ownership unrelated to the mesh partition, bodies spanning ranks, and a
// change of owners (migration) between two exchanges.
#include <meltdem/flow/navier_stokes_solver.h>
#include <meltdem/flow/obstacle_exchange.h>

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>

#include <map>

#include <catch2/catch.hpp>

using namespace dealii;
using namespace MeltDEM;
using namespace MeltDEM::Flow;

namespace
{
  /// Disks on a slanted line through the square, some across the middle
  /// (where two ranks split the mesh), moving and spinning.
  std::vector<RigidBodyState<2>>
  disks(const double shift)
  {
    std::vector<RigidBodyState<2>> states;
    for (unsigned int i = 0; i < 9; ++i)
      {
        RigidBodyState<2> s;
        s.id                  = 100 + 3 * i; // ids are not indices
        s.radius              = 0.05 + 0.01 * (i % 3);
        s.centre              = Point<2>(0.1 + 0.1 * i + shift, 0.2 + 0.07 * i);
        s.velocity[0]         = 1 - 0.2 * i;
        s.velocity[1]         = 0.1 * i;
        s.angular_velocity[0] = i % 2 ? 3. : -2.;
        states.push_back(s);
      }
    return states;
  }
} // namespace

TEST_CASE("Obstacle exchange: loads completed at the owners equal the loads "
          "of a flow that knows every body (relative 1e-12)",
          "[flow][exchange]")
{
  const MPI_Comm     comm    = MPI_COMM_WORLD;
  const unsigned int rank    = Utilities::MPI::this_mpi_process(comm),
                     n_ranks = Utilities::MPI::n_mpi_processes(comm);
  parallel::distributed::Triangulation<2> mesh(
    comm,
    Triangulation<2>::limit_level_difference_at_vertices,
    parallel::distributed::Triangulation<2>::construct_multigrid_hierarchy);
  GridGenerator::hyper_cube(mesh, 0, 1);
  mesh.refine_global(5);
  NavierStokesData data;
  data.viscosity = 1;
  NavierStokesSolver<2, 2> solver(mesh, data);
  solver.set_dirichlet(0, std::make_shared<Functions::ZeroFunction<2>>(2));
  solver.setup();
  ObstacleExchange<2> exchange(comm);
  exchange.set_flow_regions(cell_region_boxes(mesh));

  // two rounds with other owners and moved bodies: a migration
  for (const unsigned int round : {0u, 1u})
    {
      const auto all = disks(0.02 * round);
      solver.set_obstacles(all);
      solver.solve();
      // reference: every rank holds every body, one collective sum
      std::map<BodyId, RigidBodyLoad<2>> reference;
      const auto                         ref_loads = solver.obstacle_loads();
      for (unsigned int i = 0; i < all.size(); ++i)
        reference[all[i].id] = ref_loads[i];

      std::vector<RigidBodyState<2>> owned;
      for (const auto &s : all)
        if ((s.id / 3 + round) % n_ranks == rank)
          owned.push_back(s);
      const auto received = exchange.distribute(owned);
      // only bodies that reach this rank's cells, sorted by id
      for (std::size_t k = 1; k < received.size(); ++k)
        CHECK(received[k - 1].id < received[k].id);
      if (n_ranks > 1)
        {
          // some body spans both halves; none reaches every rank's cells
          // on every rank
          CHECK(exchange.n_received_total() > all.size());
          CHECK(exchange.n_received_total() < n_ranks * all.size());
        }
      else
        CHECK(received.size() == all.size());

      solver.set_obstacles(received);
      const auto loads =
        exchange.complete_loads(solver.obstacle_partial_loads());
      REQUIRE(loads.size() == owned.size());
      for (unsigned int i = 0; i < owned.size(); ++i)
        {
          const auto  &ref   = reference.at(owned[i].id);
          const double scale = ref.force.norm() + 1e-300;
          INFO("round " << round << ", body " << owned[i].id << ": force "
                        << loads[i].force << ", reference " << ref.force);
          CHECK(ref.force.norm() > 0);
          CHECK((loads[i].force - ref.force).norm() < 1e-12 * scale);
          CHECK(std::abs(loads[i].torque[0] - ref.torque[0]) <
                1e-12 * (std::abs(ref.torque[0]) + scale));
        }
    }
}

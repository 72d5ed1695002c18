// Cost of handing rigid bodies to the flow and their loads back, against
// one flow step of the same mesh. 3D box [0, 1]^3 of 16^3 cells, Q2/Q1,
// viscosity 1e-2, density 1, no-slip walls, dt = 0.01, penalty
// eta = 1e-4 s = dt / 100 by default (at 1e-8 the step with 100 moving
// spheres does not converge in 500 FGMRES iterations; 0: the automatic
// rule, here dt / 4096); N = 0, 1e2, 1e3, 1e4, 1e5
// spheres at random positions (overlaps allowed) and velocities, radii
// giving a solid fraction of 0.15 (r = 0.071 at 1e2, 0.0071 at 1e5; the
// cells are 0.0625 wide). The bodies are owned by rank (id * 7919) mod
// n_ranks, unrelated to the mesh partition (as the DEM's rank boxes are).
//   obstacle_exchange [REPEATS=5] [MAX_OBSTACLES=100000] [PENALTY=1e-4]
// Rows (medians over REPEATS, each timing the max over ranks):
//   exchange_seconds   ObstacleExchange::distribute() + complete_loads()
//   set_seconds        NavierStokesSolver::set_obstacles() of the received
//                      states (the coefficients at every quadrature point)
//   loads_seconds      NavierStokesSolver::obstacle_partial_loads()
//   step_seconds       one BDF2 step with these obstacles (the multigrid
//                      rebuilt for them, as in a coupled step), advance()
//   overhead_ratio     (exchange + set + loads) / step
// and the bodies owned and received, largest over the ranks.
#include <meltdem/flow/navier_stokes_solver.h>
#include <meltdem/flow/obstacle_exchange.h>

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

#include "benchmark_arguments.h"
#include "benchmark_tools.h"

using namespace dealii;
using namespace MeltDEM;
using namespace MeltDEM::Flow;

namespace
{
  /// Wall time of @p f, the largest over the ranks (a collective step is as
  /// slow as its slowest rank).
  double
  seconds_of(const std::function<void()> &f, const MPI_Comm comm)
  {
    MPI_Barrier(comm);
    const auto start = std::chrono::steady_clock::now();
    f();
    const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
        .count();
    return Utilities::MPI::max(s, comm);
  }
} // namespace

int
main(int argc, char **argv)
{
  const Benchmarks::Arguments args(
    argc,
    argv,
    "obstacle_exchange",
    "[REPEATS] [MAX_OBSTACLES] [PENALTY]\n  CSV of the obstacle exchange, "
    "coefficient and load costs against one flow step (3D, 16^3 cells, "
    "Q2/Q1);\n  REPEATS (default 5) timings each, obstacle counts 0, 1e2, "
    "... up to MAX_OBSTACLES (default 1e5); PENALTY: Flow/penalty [s] "
    "(default 1e-4; 0: the automatic rule).",
    3);
  const unsigned int repeats = args.integer(0, 5, 1, 1000, "REPEATS");
  const long         max_obstacles =
    args.integer(1, 100000, 100, 1000000, "MAX_OBSTACLES");
  const double penalty = args.nonnegative(2, "1e-4", "PENALTY");
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  const unsigned int rank    = Utilities::MPI::this_mpi_process(comm),
                     n_ranks = Utilities::MPI::n_mpi_processes(comm);
  if (rank == 0)
    std::printf("ranks,cells,obstacles,radius,owned_max,received_max,"
                "received_total,exchange_seconds,set_seconds,loads_seconds,"
                "step_seconds,iterations,overhead_ratio\n");

  parallel::distributed::Triangulation<3> mesh(
    comm,
    Triangulation<3>::limit_level_difference_at_vertices,
    parallel::distributed::Triangulation<3>::construct_multigrid_hierarchy);
  GridGenerator::hyper_cube(mesh, 0, 1);
  mesh.refine_global(4);
  NavierStokesData data;
  data.density   = 1;
  data.viscosity = 1e-2;
  data.penalty   = penalty;
  NavierStokesSolver<3, 2> solver(mesh, data);
  solver.set_dirichlet(0, std::make_shared<Functions::ZeroFunction<3>>(3));
  solver.setup();
  ObstacleExchange<3> exchange(comm);
  exchange.set_flow_regions(cell_region_boxes(mesh));
  const double dt = 0.01;

  std::vector<long> counts = {0};
  for (long n = 100; n <= max_obstacles; n *= 10)
    counts.push_back(n);
  for (const long n : counts)
    {
      const double radius = n > 0 ? std::cbrt(0.15 * 3 / (4 * M_PI * n)) : 0.;
      Benchmarks::Random             random{12345};
      std::vector<RigidBodyState<3>> owned;
      for (long i = 0; i < n; ++i)
        {
          RigidBodyState<3> s;
          s.id     = i;
          s.radius = radius;
          for (int d = 0; d < 3; ++d)
            s.centre[d] = radius + (1 - 2 * radius) * random();
          for (int d = 0; d < 3; ++d)
            s.velocity[d] = 2 * random() - 1;
          for (int d = 0; d < 3; ++d)
            s.angular_velocity[d] = (2 * random() - 1) / radius;
          if ((static_cast<std::uint64_t>(i) * 7919) % n_ranks == rank)
            owned.push_back(s);
        }
      std::vector<double>            t_exchange, t_set, t_loads, t_step;
      std::vector<RigidBodyState<3>> received;
      std::vector<RigidBodyLoad<3>>  loads;
      unsigned int                   iterations = 0;
      for (unsigned int r = 0; r < repeats; ++r)
        {
          double exchange_s =
            seconds_of([&] { received = exchange.distribute(owned); }, comm);
          t_set.push_back(
            seconds_of([&] { solver.set_obstacles(received); }, comm));
          std::vector<PartialLoad<3>> partial;
          t_loads.push_back(
            seconds_of([&] { partial = solver.obstacle_partial_loads(); },
                       comm));
          exchange_s +=
            seconds_of([&] { loads = exchange.complete_loads(partial); }, comm);
          t_exchange.push_back(exchange_s);
          t_step.push_back(
            seconds_of([&] { iterations = solver.advance(dt).iterations; },
                       comm));
        }
      const unsigned long owned_max =
        Utilities::MPI::max<unsigned long>(owned.size(), comm);
      const unsigned long received_max =
        Utilities::MPI::max<unsigned long>(received.size(), comm);
      const double ex  = Benchmarks::median(t_exchange),
                   set = Benchmarks::median(t_set),
                   ld  = Benchmarks::median(t_loads),
                   st  = Benchmarks::median(t_step);
      if (rank == 0)
        std::printf("%u,%u,%ld,%.4e,%lu,%lu,%lu,%.4e,%.4e,%.4e,%.4e,%u,%.4e\n",
                    n_ranks,
                    mesh.n_global_active_cells(),
                    n,
                    radius,
                    owned_max,
                    received_max,
                    exchange.n_received_total(),
                    ex,
                    set,
                    ld,
                    st,
                    iterations,
                    (ex + set + ld) / st);
      std::fflush(stdout);
    }
}

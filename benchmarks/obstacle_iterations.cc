// The flow's linear iterations with moving obstacles against the same flow
// without them (issue target: within 2x for 1 to 1e4 obstacles at the
// default penalty). 3D box [0, 1]^3 of 16^3 cells, Q2/Q1, rho 1, mu 1e-2,
// no-slip walls, dt = 0.01 s, penalty by default the automatic rule
// eta = min(dt, rho h^2 / mu) / 4096 (here dt / 4096 = 2.4e-6 s). The fluid
// starts in a vortex that vanishes on the walls,
//   u = (d psi/dy, -d psi/dx, 0), psi = U / pi sin^2(pi x) sin^2(pi y)
//   sin^2(pi z), U = 1 m/s,
// so that the obstacle-free step has a real solve to do (an obstacle-free
// fluid at rest needs no iterations). N = 0, 1, 10, 1e2, 1e3, 1e4 spheres at
// random positions (overlaps allowed), radius min(0.1, the radius of a solid
// fraction of 0.1); mode "carried": each sphere moves with the fluid's
// velocity at its centre (a suspension following the flow); mode "slip":
// that plus a random velocity of 0.1 U in each direction, and a random spin
// of 0.1 U / r. Each case starts from the same vortex and takes three BDF
// steps (the first BDF1).
//   obstacle_iterations [MAX_OBSTACLES=10000] [PENALTY=0]
// Rows: mode, obstacles, radius, iterations of the three steps, and their
// median over the obstacle-free median (the target: at most 2).
#include <meltdem/flow/navier_stokes_solver.h>
#include <meltdem/flow/obstacle_exchange.h>

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "benchmark_arguments.h"
#include "benchmark_tools.h"

using namespace dealii;
using namespace MeltDEM;
using namespace MeltDEM::Flow;

namespace
{
  /// The vortex of the header, divergence free and zero on the box faces.
  class Vortex : public Function<3>
  {
  public:
    Vortex()
      : Function<3>(3)
    {
    }

    double
    value(const Point<3> &x, const unsigned int c) const override
    {
      return velocity(x)[c];
    }

    static Tensor<1, 3>
    velocity(const Point<3> &x)
    {
      const double pi = numbers::PI;
      const double sx = std::sin(pi * x[0]), sy = std::sin(pi * x[1]),
                   sz = std::sin(pi * x[2]);
      const double cx = std::cos(pi * x[0]), cy = std::cos(pi * x[1]);
      // psi = sx^2 sy^2 sz^2 / pi: d psi/dy = 2 sx^2 sy cy sz^2, ...
      Tensor<1, 3> u;
      u[0] = 2 * sx * sx * sy * cy * sz * sz;
      u[1] = -2 * sx * cx * sy * sy * sz * sz;
      return u;
    }
  };


} // namespace

int
main(int argc, char **argv)
{
  const Benchmarks::Arguments args(
    argc,
    argv,
    "obstacle_iterations",
    "[MAX_OBSTACLES] [PENALTY]\n  CSV of the flow's FGMRES iterations per "
    "BDF step with 0, 1, 10, ... up to MAX_OBSTACLES (default 1e4) moving "
    "spheres in a vortex (3D, 16^3 cells, Q2/Q1); PENALTY: Flow/penalty [s] "
    "(default 0: the automatic rule).",
    2);
  const long max_obstacles =
    args.integer(0, 10000, 1, 1000000, "MAX_OBSTACLES");
  const std::string penalty_text = args.text(1, "0");
  const double      penalty      = args.nonnegative(1, "0", "PENALTY");
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  const unsigned int rank    = Utilities::MPI::this_mpi_process(comm),
                     n_ranks = Utilities::MPI::n_mpi_processes(comm);
  if (rank == 0)
    std::printf("ranks,cells,penalty,mode,obstacles,radius,iterations_1,"
                "iterations_2,iterations_3,ratio_to_obstacle_free\n");

  parallel::distributed::Triangulation<3> mesh(
    comm,
    Triangulation<3>::limit_level_difference_at_vertices,
    parallel::distributed::Triangulation<3>::construct_multigrid_hierarchy);
  GridGenerator::hyper_cube(mesh, 0, 1);
  mesh.refine_global(4);
  NavierStokesData data;
  data.density           = 1;
  data.viscosity         = 1e-2;
  data.penalty           = penalty;
  data.tolerance         = 1e-10;
  const double        dt = 0.01;
  ObstacleExchange<3> exchange(comm);
  exchange.set_flow_regions(cell_region_boxes(mesh));

  std::vector<long> counts = {0};
  for (long n = 1; n <= max_obstacles; n *= 10)
    counts.push_back(n);
  unsigned int baseline = 0;
  for (const std::string mode : {"carried", "slip"})
    for (const long n : counts)
      {
        if (n == 0 && mode == "slip")
          continue;
        const double radius =
          n > 0 ? std::min(0.1, std::cbrt(0.1 * 3 / (4 * M_PI * n))) : 0.;
        Benchmarks::Random             random{2024};
        std::vector<RigidBodyState<3>> owned;
        for (long i = 0; i < n; ++i)
          {
            RigidBodyState<3> s;
            s.id     = i;
            s.radius = radius;
            for (int d = 0; d < 3; ++d)
              s.centre[d] = radius + (1 - 2 * radius) * random();
            s.velocity = Vortex::velocity(s.centre);
            for (int d = 0; d < 3; ++d)
              {
                const double slip = 0.1 * (2 * random() - 1);
                const double spin = 0.1 * (2 * random() - 1) / radius;
                if (mode == "slip")
                  {
                    s.velocity[d] += slip;
                    s.angular_velocity[d] = spin;
                  }
              }
            if ((static_cast<std::uint64_t>(i) * 7919) % n_ranks == rank)
              owned.push_back(s);
          }
        // a fresh solver from the same vortex for every case
        NavierStokesSolver<3, 2> solver(mesh, data);
        solver.set_dirichlet(0,
                             std::make_shared<Functions::ZeroFunction<3>>(3));
        solver.setup();
        solver.set_initial_velocity(Vortex());
        solver.set_obstacles(exchange.distribute(owned));
        std::vector<unsigned int> iterations;
        for (unsigned int step = 0; step < 3; ++step)
          iterations.push_back(solver.advance(dt).iterations);
        const unsigned int m = Benchmarks::median(iterations);
        if (n == 0)
          baseline = m;
        if (rank == 0)
          std::printf("%u,%u,%s,%s,%ld,%.4e,%u,%u,%u,%.3f\n",
                      n_ranks,
                      mesh.n_global_active_cells(),
                      penalty > 0 ? penalty_text.c_str() : "automatic",
                      mode.c_str(),
                      n,
                      radius,
                      iterations[0],
                      iterations[1],
                      iterations[2],
                      baseline > 0 ? double(m) / baseline : 0.);
        std::fflush(stdout);
      }
}

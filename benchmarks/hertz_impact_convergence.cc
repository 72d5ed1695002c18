// Error against time step and run time for the Hertz impact of two spheres:
// peak force, largest overlap and contact duration of an elastic impact
// against the analytic Hertz values, and the restitution error of a damped
// impact (e = 0.5) for both normal-force models, with the wall time of each
// run (median of repeats). Each error is the largest over 8 positions of the
// contact start within a time step (the error of a single run depends on
// that phase). CSV on standard output.
//
//   hertz_impact_convergence [repeats=5]
#include <meltdem/dem/binary_impact.h>
#include <meltdem/dem/dem_solver.h>
#include <meltdem/dem/time_step.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <vector>

#include "benchmark_arguments.h"

using namespace MeltDEM;
using namespace MeltDEM::DEM;

namespace
{
  ContactProperties
  properties(const double e, const NormalForceModel model)
  {
    MaterialData m;
    m.youngs_modulus = 1e8;
    m.poisson_ratio  = 0.3;
    m.density        = 2500;
    MaterialPairData pair;
    pair.restitution      = e;
    pair.sliding_friction = 0;
    ContactModelData data;
    data.normal_force = model;
    return ContactProperties({m}, {{pair}}, data);
  }

  /// median wall time of @p repeats calls of @p run [s]
  double
  median_seconds(const unsigned int repeats, const std::function<void()> &run)
  {
    std::vector<double> t;
    for (unsigned int k = 0; k < repeats; ++k)
      {
        const auto start = std::chrono::steady_clock::now();
        run();
        t.push_back(std::chrono::duration<double>(
                      std::chrono::steady_clock::now() - start)
                      .count());
      }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
  }
} // namespace

int
main(int argc, char **argv)
{
  const MeltDEM::Benchmarks::Arguments args(
    argc,
    argv,
    "hertz_impact_convergence",
    "[REPEATS]\n  CSV of the Hertz impact errors against steps per contact and "
    "run time; REPEATS (default 5) timings each.",
    1);
  const unsigned int repeats = args.integer(0, 5, 1, 1000, "REPEATS");
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double                             R = 1e-3, v = 1.0;

  const auto elastic = properties(1.0, NormalForceModel::hertz);
  const auto damped  = properties(0.5, NormalForceModel::hertz);
  const auto clipped = properties(0.5, NormalForceModel::hertz_non_attractive);
  const double m     = 4. / 3. * M_PI * R * R * R * 2500;
  const auto   exact =
    hertz_impact(m / 2, R / 2, elastic(0, 0).youngs_modulus, v);

  std::printf(
    "steps_per_contact,dt,peak_force_error,max_overlap_error,duration_error,"
    "restitution_error_hertz,restitution_error_non_attractive,seconds\n");
  for (const double n : {5.,
                         7.,
                         10.,
                         14.,
                         20.,
                         28.,
                         40.,
                         57.,
                         80.,
                         113.,
                         160.,
                         226.,
                         320.,
                         453.,
                         640.,
                         1280.})
    {
      const double dt = exact.duration / n;
      double force = 0, overlap = 0, duration = 0, e_hertz = 0, e_clipped = 0;
      const double seconds =
        median_seconds(
          repeats,
          [&]() {
            for (int phase = 0; phase < 8; ++phase)
              {
                const double gap = 1e-3 * R + phase / 8. * v * dt;
                const auto   a =
                  measure_binary_impact<3>(elastic, R, R, v, dt, gap);
                const auto b =
                  measure_binary_impact<3>(damped, R, R, v, dt, gap);
                const auto c =
                  measure_binary_impact<3>(clipped, R, R, v, dt, gap);
                force    = std::max(force,
                                 std::abs(a.max_force - exact.max_force) /
                                   exact.max_force);
                overlap  = std::max(overlap,
                                   std::abs(a.max_overlap - exact.max_overlap) /
                                     exact.max_overlap);
                duration = std::max(duration,
                                    std::abs(a.duration - exact.duration) /
                                      exact.duration);
                e_hertz =
                  std::max(e_hertz, std::abs(b.restitution - 0.5) / 0.5);
                e_clipped =
                  std::max(e_clipped, std::abs(c.restitution - 0.5) / 0.5);
              }
          }) /
        8;
      std::printf("%g,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e\n",
                  n,
                  dt,
                  force,
                  overlap,
                  duration,
                  e_hertz,
                  e_clipped,
                  seconds);
    }
  return 0;
}

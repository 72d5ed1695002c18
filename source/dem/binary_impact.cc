#include <meltdem/core/exceptions.h>
#include <meltdem/dem/binary_impact.h>
#include <meltdem/dem/dem_solver.h>

namespace MeltDEM::DEM
{
  template <int dim>
  BinaryImpact
  measure_binary_impact(const ContactProperties &properties,
                        const double             r0,
                        const double             r1,
                        const double             v,
                        const double             dt,
                        const double             initial_gap)
  {
    DEMSolver<dim> solver(properties, DEMSolverSettings<dim>());
    const double   rho = properties.material(0).density;
    const double   gap = initial_gap > 0 ? 0.5 * initial_gap : 1e-3 * r0;
    Point<dim>     x0, x1;
    Tensor<1, dim> v0, v1;
    x0[0] = -r0 - gap;
    // gap: half the distance between the surfaces (pairs), or all of it (wall)
    if (r1 == 0)
      x0[0] = -r0 - 2 * gap;
    if (r1 > 0)
      {
        x1[0] = r1 + gap;
        v0[0] = 0.5 * v;
        v1[0] = -0.5 * v;
        solver.particles().add(0, x0, r0, rho, 0, v0);
        solver.particles().add(1, x1, r1, rho, 0, v1);
      }
    else
      {
        v0[0] = v;
        solver.particles().add(0, x0, r0, rho, 0, v0);
        Tensor<1, dim> n;
        n[0] = -1;
        solver.add_wall(std::make_unique<PlaneWall<dim>>(Point<dim>(), n, 0));
      }
    solver.initialize();
    const auto &p       = solver.particles();
    const auto  overlap = [&]() {
      const int a = p.find(0);
      if (r1 > 0)
        {
          const int b = p.find(1);
          return p.radius[a] + p.radius[b] -
                 (p.position[b] - p.position[a]).norm();
        }
      return p.radius[a] + p.position[a][0];
    };

    BinaryImpact result;
    double       t_start = -1, previous_overlap = overlap(), previous_time = 0;
    // generous bound: strongly damped contacts last longer than the elastic t_c
    const double free_flight = 4 * gap / v;
    while (result.steps < 100000000UL)
      {
        solver.step(dt);
        ++result.steps;
        const double delta = overlap();
        const double force = p.force[p.find(0)].norm();
        result.max_force   = std::max(result.max_force, force);
        result.max_overlap = std::max(result.max_overlap, delta);
        if (t_start < 0 && delta > 0)
          t_start = previous_time + (solver.time() - previous_time) *
                                      (-previous_overlap) /
                                      (delta - previous_overlap);
        if (t_start >= 0 && delta <= 0 && previous_overlap > 0)
          result.duration = previous_time +
                            (solver.time() - previous_time) * previous_overlap /
                              (previous_overlap - delta) -
                            t_start;
        // separated and free of force (an attractive tail ends with the
        // overlap)
        if (result.duration > 0 && force == 0)
          break;
        if (t_start < 0 && solver.time() > 10 * free_flight)
          throw SimulationError(
            "measure_binary_impact: the particles never touched");
        previous_overlap = delta;
        previous_time    = solver.time();
      }
    const int    a = p.find(0);
    const double separation_speed =
      r1 > 0 ? p.velocity[p.find(1)][0] - p.velocity[a][0] : -p.velocity[a][0];
    result.restitution = separation_speed / v;
    return result;
  }



  template BinaryImpact
  measure_binary_impact<2>(const ContactProperties &,
                           const double,
                           const double,
                           const double,
                           const double,
                           const double);
  template BinaryImpact
  measure_binary_impact<3>(const ContactProperties &,
                           const double,
                           const double,
                           const double,
                           const double,
                           const double);
} // namespace MeltDEM::DEM

#include <meltdem/core/exceptions.h>
#include <meltdem/coupling/coupled_problem.h>

#include <deal.II/base/mpi.h>

#include <algorithm>

// The short-range models of a coupled run (doc/coupling.md): the ranges of
// the lubrication and of the repulsion from the finest flow cell, checked
// against the DEM's skin and step, and printed at start-up.
namespace MeltDEM::Coupling
{
  template <int dim>
  void
  CoupledProblem<dim>::describe_lubrication(const double dem_dt)
  {
    const double cells =
      data.lubrication_range < 0 ? 1. : data.lubrication_range;
    const double range = cells * flow.cell_size();
    // pairs across ranks or periodic faces are found among the ghosts,
    // which reach h_c beyond contact only up to half the DEM's skin
    const bool ghosts = Utilities::MPI::n_mpi_processes(comm) > 1 ||
                        !data.dem.periodic_directions.empty();
    const double skin       = dem.solver().contact_detection().skin();
    const double pair_range = ghosts ? std::min(range, 0.5 * skin) : range;
    lubrication->set(range, pair_range, data.lubrication_roughness, dem_dt);
    const auto &p     = dem.solver().particles();
    double      floor = 0;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      floor = std::max(floor,
                       lubrication->smallest_gap(
                         p.radius[i],
                         1. / p.inverse_mass[i],
                         LubricationLoads<dim>::depth(p, p.radius[i])) /
                         p.radius[i]);
    floor = Utilities::MPI::max(floor, comm);
    log << "  lubrication below gaps of " << range << " m (" << cells
        << " cells) to walls";
    if (pair_range < range)
      log << ", of " << pair_range
          << " m between particles (half the DEM's skin, which the "
             "ghosts reach: raise 'Contact detection/skin' to "
          << 2 * range << " m for the full range)";
    else
      log << " and between particles";
    log << "; smallest gap to a wall " << floor << " radii";
    if (floor > data.lubrication_roughness * (1 + 1e-12))
      log << " (raised from the roughness " << data.lubrication_roughness
          << " so that the DEM step can follow the damping)";
    log << "\n";
  }



  template <int dim>
  void
  CoupledProblem<dim>::describe_repulsion(const double dem_dt)
  {
    const double zeta = data.repulsion_range * flow.cell_size();
    // pairs across ranks or periodic faces are found among the ghosts,
    // which reach zeta beyond contact only up to half the DEM's skin; the
    // limit holds on one rank too, so that 1 and 2 ranks agree
    const double skin = dem.solver().contact_detection().skin();
    check_input(zeta <= 0.5 * skin * (1 + 1e-12),
                "parameter 'Coupled scene/repulsion range'",
                to_string(data.repulsion_range),
                "a range of at most half the DEM's skin (" +
                  to_string(0.5 * skin) +
                  " m; the ghost particles reach "
                  "no farther): raise 'Contact detection/skin' to at least " +
                  to_string(2 * zeta) + " m or lower the range");
    repulsion->set_range(zeta);
    const double number =
      Utilities::MPI::max(repulsion->stiffness_number(dem.solver().particles(),
                                                      dem_dt),
                          comm);
    check_input(number <= 0.5,
                "parameter 'Coupled scene/repulsion strength'",
                to_string(data.repulsion_strength),
                "a repulsion whose stiffness the DEM step follows: DEM step x "
                "sqrt(2 F_0 / zeta / m_e) is " +
                  to_string(number) +
                  " and must stay at most 0.5; lower the strength or raise "
                  "the range");
    log << "  repulsion below gaps of " << zeta << " m ("
        << data.repulsion_range << " cells) to walls and between particles, "
        << data.repulsion_strength
        << " buoyant weights at contact; DEM step x sqrt(stiffness / mass) "
        << number << "\n";
  }



  template void
  CoupledProblem<2>::describe_lubrication(const double);
  template void
  CoupledProblem<3>::describe_lubrication(const double);
  template void
  CoupledProblem<2>::describe_repulsion(const double);
  template void
  CoupledProblem<3>::describe_repulsion(const double);
} // namespace MeltDEM::Coupling

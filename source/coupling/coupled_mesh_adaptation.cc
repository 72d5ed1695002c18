#include <meltdem/core/checkpoint.h>
#include <meltdem/core/exceptions.h>
#include <meltdem/core/mesh_flags.h>
#include <meltdem/core/mesh_limits.h>
#include <meltdem/coupling/coupled_problem.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <algorithm>
#include <cmath>
#include <limits>

// The flow mesh against the particles (doc/coupling.md): the check that it
// resolves them, and the refinement that follows them (the levels from
// 'cells per diameter', the flagging against all particles and the mesh
// change with the flow state carried over).
namespace MeltDEM::Coupling
{
  template <int dim>
  double
  CoupledProblem<dim>::uniform_cell_size() const
  {
    double h = std::numeric_limits<double>::infinity();
    for (int d = 0; d < dim; ++d)
      h = std::min(h,
                   (geometry->upper[d] - geometry->lower[d]) /
                     geometry->cells[d]);
    return h / std::pow(2., data.refinements);
  }


  template <int dim>
  void
  CoupledProblem<dim>::check_resolution() const
  {
    const double smallest = smallest_radius();
    // the mask's band lies inside the sphere: a radius below its width
    // leaves no fully covered point, and below about a cell none at all
    const double width = data.flow.mask_width * flow.cell_size();
    if (smallest < width)
      throw SimulationError(
        "at t = " + to_string(dem.time()) + " s a particle of radius " +
        to_string(smallest) + " m is smaller than the flow's mask width " +
        to_string(width) +
        " m (Flow/mask width times the cell size): the flow cannot resolve "
        "it. Refine the flow mesh ('Coupled scene/refinements' or "
        "'subdivisions') to at least " +
        std::to_string(static_cast<int>(std::ceil(width / smallest))) +
        " times as many cells per direction, or use larger particles.");
  }



  template <int dim>
  double
  CoupledProblem<dim>::relief_reach() const
  {
    const auto &set = flow.obstacle_set();
    return set.relief_distance() > 0 ? set.relief_distance() + set.width() : 0.;
  }



  template <int dim>
  bool
  CoupledProblem<dim>::adapt_mesh(const bool transfer)
  {
    // every rank flags its own cells against all particles: the band
    // reaches beyond the spheres the obstacle exchange hands out
    const auto         &p = dem.solver().particles();
    std::vector<double> mine;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      {
        for (int d = 0; d < dim; ++d)
          mine.push_back(p.position[i][d]);
        mine.push_back(p.radius[i]);
      }
    std::vector<RigidBodyState<dim>> all;
    for (const auto &part : Utilities::MPI::all_gather(comm, mine))
      for (std::size_t k = 0; k + dim < part.size(); k += dim + 1)
        {
          RigidBodyState<dim> s;
          for (int d = 0; d < dim; ++d)
            s.centre[d] = part[k + d];
          s.radius = part[k + dim];
          all.push_back(s);
        }
    bool changed = false;
    // a cell moves one level per pass
    const std::string where = "parameter 'Coupled scene/cells per diameter' "
                              "(adapting the mesh to the moving particles)";
    for (unsigned int pass = 0;
         pass < particle_levels &&
         geometry->flag_for_obstacles(mesh,
                                      all,
                                      particle_levels,
                                      refinement_margin) &&
         flags_change_mesh(mesh, where);
         ++pass)
      {
        // then the cells coarser than their periodic neighbour
        do
          {
            if (transfer)
              flow.prepare_mesh_change();
            mesh.execute_coarsening_and_refinement();
            if (transfer)
              flow.finish_mesh_change();
          }
        while (geometry->flag_periodic_mismatch(mesh));
        changed = true;
      }
    if (changed)
      {
        ++mesh_changes;
        // cells stored as a restart would store them (bit for bit
        // continuation)
        const Flow::FlowTimeHistory levels = flow.time_history();
        if (transfer)
          flow.prepare_serialization();
        rebuild_mesh_storage<dim>(
          mesh,
          [&](auto &m) { geometry->create_coarse_mesh(m); },
          data.dem.output.directory);
        if (transfer)
          {
            flow.setup_from_serialization(levels);
            exchange.set_flow_regions(Flow::cell_region_boxes(mesh));
          }
      }
    travel            = 0;
    adapted_particles = all.size();
    return changed;
  }



  template <int dim>
  void
  CoupledProblem<dim>::setup_particle_refinement()
  {
    if (!(data.cells_per_diameter > 0))
      return;
    // the levels that give the smallest particle the cells per
    // diameter asked for
    const double r = smallest_radius();
    const double h = uniform_cell_size();
    check_input(std::isfinite(r),
                "parameter 'Coupled scene/cells per diameter'",
                to_string(data.cells_per_diameter),
                "0 in a scene without particles at its start (the "
                "levels follow from the smallest particle)");
    const double levels =
      std::max(0.,
               std::ceil(std::log2(data.cells_per_diameter * h / (2 * r)) -
                         1e-9));
    check_input(levels <= 6,
                "parameter 'Coupled scene/cells per diameter'",
                to_string(data.cells_per_diameter) + " (" + to_string(levels) +
                  " levels above the uniform mesh of h = " + to_string(h) +
                  " m)",
                "at most 6 levels above the uniform mesh: refine it "
                "('Coupled scene/refinements')");
    check_input(data.refinement_zone > 0,
                "parameter 'Coupled scene/refinement zone'",
                to_string(data.refinement_zone),
                "a half width > 0 radii");
    particle_levels   = static_cast<unsigned int>(levels);
    refinement_margin = data.refinement_zone * r;
    check_input(!restarted || restored_levels == particle_levels,
                "checkpoint in '" + checkpoints + "'",
                "written with " + std::to_string(restored_levels) +
                  " particle levels, this scene has " +
                  std::to_string(particle_levels),
                "the 'Coupled scene/cells per diameter' of the "
                "interrupted run");
    // the adapted mesh's size before it is built: each particle's band
    // (the shell within max(margin, h_f) of its surface, in cells h_f) and
    // the grading around it: a cell of size h is refined within its
    // diameter sqrt(dim) h of the surface, a shell of 2 sqrt(dim) h whose
    // 2^dim children per cell give 2^dim 2 sqrt(dim) S / h^(dim-1) cells
    // one level finer; summed over the levels (ratio 2^(1-dim)) from the
    // finest, c_g S / h_f^(dim-1) with c_g = 4 sqrt(dim) / (1 - 2^(1-dim)).
    // Bounded by the mesh refined everywhere.
    const double h_f     = h / std::pow(2., particle_levels);
    const double reach   = std::max(refinement_margin, h_f);
    const auto   measure = [](const double radius) {
      return dim == 2 ? numbers::PI * radius * radius :
                          4. / 3. * numbers::PI * radius * radius * radius;
    };
    const double grading =
      4 * std::sqrt(double(dim)) / (1 - std::pow(2., 1 - dim));
    const auto &p    = dem.solver().particles();
    double      band = 0;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      {
        const double ri      = p.radius[i];
        const double surface = dim == 2 ?
                                 2 * numbers::PI * (ri + reach) :
                                 4 * numbers::PI * (ri + reach) * (ri + reach);
        band += (measure(ri + reach) - measure(std::max(ri - reach, 0.))) /
                  std::pow(h_f, dim) +
                grading * surface / std::pow(h_f, dim - 1);
      }
    const double uniform = mesh.n_global_active_cells();
    const double estimate =
      uniform + std::min(Utilities::MPI::sum(band, comm),
                         uniform * (std::pow(2., dim * particle_levels) - 1));
    check_mesh_memory(estimate,
                      dim,
                      "parameter 'Coupled scene/cells per diameter' (" +
                        to_string(data.cells_per_diameter) + ", " +
                        std::to_string(particle_levels) +
                        " levels around the particles)",
                      comm);
    log << "Refinement following the particles: " << particle_levels
        << " levels above the uniform mesh (h = " << h << " m), "
        << 2 * r / (h / std::pow(2., particle_levels))
        << " cells per diameter of the smallest particle within "
        << refinement_margin
        << " m of each surface (at least a cell); the mesh adapts "
           "whenever a particle has moved half that; estimated at most "
        << static_cast<unsigned long>(estimate) << " cells\n";
  }



  template double
  CoupledProblem<2>::uniform_cell_size() const;
  template double
  CoupledProblem<3>::uniform_cell_size() const;
  template double
  CoupledProblem<2>::relief_reach() const;
  template double
  CoupledProblem<3>::relief_reach() const;
  template bool
  CoupledProblem<2>::adapt_mesh(const bool);
  template bool
  CoupledProblem<3>::adapt_mesh(const bool);
  template void
  CoupledProblem<2>::check_resolution() const;
  template void
  CoupledProblem<3>::check_resolution() const;
  template void
  CoupledProblem<2>::setup_particle_refinement();
  template void
  CoupledProblem<3>::setup_particle_refinement();
} // namespace MeltDEM::Coupling

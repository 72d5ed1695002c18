#include <meltdem/coupling/coupled_problem.h>
#include <meltdem/flow/flow_field_output.h>

#include <deal.II/base/mpi.h>
#include <deal.II/numerics/data_out.h>

// The coupled scene's outputs per flow step: coupling.csv (doc/coupling.md,
// "The scene") and the flow frames.
namespace MeltDEM::Coupling
{
  template <int dim>
  void
  CoupledProblem<dim>::postprocess(const bool final)
  {
    SectionTimer::Scope scope(&timer, "coupling output");
    if (final)
      dem.postprocess(true);
    const auto     fs = flow.statistics();
    Tensor<1, dim> total;
    for (const auto &l : loads)
      total += l.force;
    for (int d = 0; d < dim; ++d)
      total[d] = Utilities::MPI::sum(total[d], comm);
    const unsigned int n_particles =
      Utilities::MPI::sum(dem.solver().particles().n_owned(), comm);
    // the momentum balance: the fluid's over the whole box (masks included;
    // in 2D times the disk thickness, per unit depth without one), the
    // particles', and that of the fluid inside them, which moved with the
    // particles' velocities of the last flow step
    const auto    &p     = dem.solver().particles();
    const double   depth = p.disk_thickness() > 0 ? p.disk_thickness() : 1.;
    const double   liquid_volume = phases ? phases->liquid_volume() : 0.;
    Tensor<1, dim> particle_momentum, inner_momentum, withheld;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      particle_momentum += p.velocity[i] / p.inverse_mass[i];
    for (int d = 0; d < dim; ++d)
      {
        particle_momentum[d] = Utilities::MPI::sum(particle_momentum[d], comm);
        inner_momentum[d] = Utilities::MPI::sum(inner_fluid_momentum[d], comm);
        withheld[d]       = Utilities::MPI::sum(damping_withheld[d], comm);
      }
    if (root)
      {
        std::vector<double> row = {dem.time(),
                                   double(step),
                                   double(step > 0 ? last_substeps : 0),
                                   double(last_iterations),
                                   fs.kinetic_energy,
                                   fs.max_velocity,
                                   double(n_particles)};
        for (int d = 0; d < dim; ++d)
          row.push_back(total[d]);
        row.push_back(largest_damping);
        row.push_back(obstacle_courant);
        row.push_back(largest_load_ratio);
        if (!phases)
          for (int d = 0; d < dim; ++d)
            row.push_back(data.flow.density * domain_volume * depth *
                          fs.mean_velocity[d]);
        for (int d = 0; d < dim; ++d)
          row.push_back(particle_momentum[d]);
        for (int d = 0; d < dim; ++d)
          row.push_back(inner_momentum[d]);
        for (int d = 0; d < dim; ++d)
          row.push_back(withheld[d]);
        if (phases)
          row.push_back(liquid_volume);
        csv.add_row(row);
      }
    if (data.vtu_interval > 0 && (step % data.vtu_interval == 0 || final))
      write_frame();
  }



  template <int dim>
  void
  CoupledProblem<dim>::write_frame()
  {
    DataOut<dim> out;
    Flow::add_flow_fields(out, flow);
    if (phases)
      phases->add_fields(out);
    out.build_patches(flow.mapping(), 2);
    frames.write(out, dem.time());
  }



  template void
  CoupledProblem<2>::postprocess(const bool);
  template void
  CoupledProblem<3>::postprocess(const bool);
  template void
  CoupledProblem<2>::write_frame();
  template void
  CoupledProblem<3>::write_frame();
} // namespace MeltDEM::Coupling

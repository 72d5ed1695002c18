#include <meltdem/two_phase/two_phase_scene_data.h>

#include <deal.II/base/numbers.h>

#include <cmath>
#include <limits>

namespace MeltDEM::TwoPhase
{
  void
  TwoPhaseSceneData::add_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Two phase scene");
    {
      prm.enter_subsection("Geometry");
      prm.add_parameter("lower corner", lower, "Lower corner of the box [m].");
      prm.add_parameter("upper corner", upper, "Upper corner of the box [m].");
      prm.add_parameter("subdivisions",
                        subdivisions,
                        "Coarse cells per direction.");
      prm.add_parameter("refinements",
                        refinements,
                        "Global refinements of the coarse mesh.",
                        Patterns::Integer(0, 12));
      prm.add_parameter("no slip boundaries",
                        no_slip,
                        "Box faces with u = 0 (ids 0/1: x min/max, 2/3: y, "
                        "4/5: z), comma separated.");
      prm.add_parameter("free slip boundaries",
                        free_slip,
                        "Box faces with u . n = 0 and no tangential traction; "
                        "faces in neither list are do-nothing outflows.");
      prm.add_parameter("interface refinements",
                        interface_refinements,
                        "Extra refinement levels where the interface profile "
                        "is; the interface width follows the finest cells.",
                        Patterns::Integer(0, 6));
      prm.add_parameter("refinement interval",
                        refinement_interval,
                        "With interface refinements: adapt the mesh every "
                        "this many steps (velocity, pressure and phi carried "
                        "over).",
                        Patterns::Integer(1));
      prm.leave_subsection();

      prm.enter_subsection("Interface");
      prm.add_parameter("shape",
                        shape,
                        "Phase 1 (phi = 1): a bubble or drop (disk, sphere "
                        "in 3D), or a layer below 'layer height' along the "
                        "last coordinate (a pool; gas above).",
                        Patterns::Selection("bubble|layer"));
      prm.add_parameter("centre", centre, "Bubble centre [m].");
      prm.add_parameter("radius", radius, "Bubble radius [m].");
      prm.add_parameter("layer height",
                        layer_height,
                        "Mean height of the layer's surface [m].");
      prm.add_parameter("amplitude",
                        amplitude,
                        "Amplitude of a cosine wave on the layer's surface, "
                        "one wavelength across the box in x [m].");
      prm.leave_subsection();

      prm.enter_subsection("Phases");
      prm.add_parameter("density 1",
                        density_1,
                        "rho of phase 1 (phi = 1) [kg/m^3].");
      prm.add_parameter("viscosity 1", viscosity_1, "mu of phase 1 [Pa s].");
      prm.add_parameter("density 2", density_2, "rho of phase 2 [kg/m^3].");
      prm.add_parameter("viscosity 2", viscosity_2, "mu of phase 2 [Pa s].");
      prm.add_parameter("surface tension",
                        surface_tension,
                        "sigma [N/m] (continuum surface force).");
      prm.add_parameter("gravity", gravity, "g [m/s^2].");
      prm.add_parameter("balanced force",
                        balanced_force,
                        "Surface tension sigma kappa grad G(phi) with G(phi) "
                        "interpolated in the pressure space, so that a "
                        "constant curvature is balanced by the pressure "
                        "exactly (false: grad phi of the level set's "
                        "space).");
      prm.leave_subsection();

      prm.enter_subsection("Time");
      prm.add_parameter("end time", end_time, "T [s].");
      prm.add_parameter("time step",
                        time_step,
                        "dt [s]; 0: the smaller of the Courant step and the "
                        "capillary limit. A given step above the capillary "
                        "limit is refused.");
      prm.add_parameter("Courant number",
                        courant_number,
                        "C in dt = C h / (k max |u|).");
      prm.leave_subsection();

      prm.enter_subsection("Output");
      prm.add_parameter("directory", directory, "Output directory.");
      prm.add_parameter("vtu interval",
                        vtu_interval,
                        "Write a VTU frame every this many steps (0: at the "
                        "end only).");
      prm.add_parameter("progress interval",
                        progress_interval,
                        "Wall-clock seconds between progress lines.");
      prm.add_parameter("timer summary", timer_summary, "Print the timers.");
      prm.add_parameter("pressure points",
                        pressure_points,
                        "Empty, or two points 'x_a; x_b': p(x_a) - p(x_b) "
                        "as the column pressure_difference of "
                        "statistics.csv [Pa].");
      prm.leave_subsection();
    }
    prm.leave_subsection();
  }



  double
  capillary_time_step(const double rho_1,
                      const double rho_2,
                      const double sigma,
                      const double dx)
  {
    return sigma > 0 ? std::sqrt((rho_1 + rho_2) * dx * dx * dx /
                                 (4. * numbers::PI * sigma)) :
                       std::numeric_limits<double>::infinity();
  }
} // namespace MeltDEM::TwoPhase

#include <meltdem/core/exceptions.h>
#include <meltdem/level_set/level_set_data.h>

#include <cmath>
#include <utility>

namespace MeltDEM::LevelSet
{
  void
  LevelSetData::add_parameters(ParameterHandler &prm)
  {
    prm.add_parameter("degree",
                      degree,
                      "Degree p of the continuous Q_p level-set elements.",
                      Patterns::Integer(1, 2));
    prm.add_parameter(
      "interface width",
      interface_width,
      "Thickness eps of the tanh profile in node spacings h_min/p (>= 1: "
      "a thinner profile is not resolved by the mesh).");
    prm.add_parameter("reinitialization steps",
                      reinitialization_steps,
                      "Pseudo-time steps of the conservative "
                      "reinitialisation after every time step (0: none).");
    prm.add_parameter("reinitialization interval",
                      reinitialization_interval,
                      "Reinitialise after every this many time steps "
                      "(measured on the single vortex at 32^2 Q2 cells: "
                      "every 10 steps halves the shape error of every step).",
                      Patterns::Integer(1));
    prm.add_parameter(
      "reinitialization diffusion",
      reinitialization_diffusion,
      "The reinitialisation's diffusion along the normal: explicit (forward "
      "Euler) or implicit (a CG solve of (M + dtau eps K_n) per pseudo-time "
      "step, whose step may then be 15 times larger). Between "
      "reinitialisations the flow's strain deforms the profile and the "
      "interface feels it: a standing wave gains energy the faster, the "
      "slower the profile relaxes (doc/two_phase.md).",
      Patterns::Selection("explicit|implicit"));
    prm.add_parameter("reinitialization step",
                      reinitialization_step,
                      "Pseudo-time step as a fraction of its limit: with "
                      "explicit diffusion its forward-Euler limit 2 "
                      "(h_min/p)^2 / (dim c_p eps), with implicit diffusion "
                      "eps (half the linear bound of the explicit "
                      "compression term); at most 0.9.");
    prm.add_parameter(
      "normals",
      normals,
      "Normals of the reinitialisation and the curvature: level set "
      "(grad phi/|grad phi|) or profile distance (-grad d/|grad d| of the "
      "distance d = eps ln((1 - phi)/phi) of the tanh profile, nearly "
      "linear across it: a static drop's curvature 0.8% rms instead of 45% "
      "at 16 cells per diameter).",
      Patterns::Selection("level set|profile distance"));
    prm.add_parameter(
      "volume correction",
      volume_correction,
      "After every step add lambda phi (1 - phi) to phi, lambda such that int "
      "phi dx keeps its initial value: the tanh profile moves by lambda eps "
      "along its normal, the same everywhere on the interface. For closed "
      "domains (no inflow or outflow of either phase).");
    prm.add_parameter(
      "normal filter",
      normal_filter,
      "Length l of the Helmholtz filter (M + l^2 K) n = int w n_q of the "
      "normals, in node spacings h_min/degree (0: none). With l > 0 the "
      "reinitialisation uses these continuous normals instead of those at "
      "the quadrature points.",
      Patterns::Double(0));
    prm.add_parameter("curvature filter",
                      curvature_filter,
                      "Length l of the Helmholtz filter (M + l^2 K) kappa = "
                      "int grad w . n of the curvature, in node spacings "
                      "(0: none).",
                      Patterns::Double(0));
    prm.add_parameter(
      "refinement band layers",
      refinement_band_layers,
      "With interface refinements: cell layers (of the neighbours' size) "
      "added around the cells where the profile reaches 1e-4 (refined) and "
      "1e-6 (kept), for flows that reach beyond the profile (a surface "
      "wave's flow decays over 1/k). 0: the profile's band only. The layers "
      "do not cross periodic faces.",
      Patterns::Integer(0, 64));
    prm.add_parameter("tolerance",
                      tolerance,
                      "Relative residual of the mass-matrix solves.");
  }



  void
  LevelSetData::check(const std::string &section) const
  {
    check_input(interface_width >= 1 && std::isfinite(interface_width),
                "parameter '" + section + "/interface width'",
                to_string(interface_width) +
                  " node spacings: thinner than the mesh resolves",
                "a width >= 1 (in units of h_min/degree)");
    check_input(reinitialization_step > 0 && reinitialization_step <= 0.9,
                "parameter '" + section + "/reinitialization step'",
                to_string(reinitialization_step),
                "0 < factor <= 0.9 (stability of the explicit terms)");
    for (const auto &[name, value] :
         {std::pair<const char *, double>{"normal filter", normal_filter},
          {"curvature filter", curvature_filter}})
      check_input(value >= 0 && value <= 100 && std::isfinite(value),
                  "parameter '" + section + "/" + name + "'",
                  to_string(value),
                  "a filter length 0 <= l <= 100 node spacings");
    check_input(tolerance > 0 && tolerance < 1,
                "parameter '" + section + "/tolerance'",
                to_string(tolerance),
                "0 < tolerance < 1");
  }
} // namespace MeltDEM::LevelSet

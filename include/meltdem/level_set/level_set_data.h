#ifndef meltdem_level_set_level_set_data_h
#define meltdem_level_set_level_set_data_h

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace MeltDEM::LevelSet
{
  using namespace dealii;

  /// Parameters of the conservative level set (subsection "Level set").
  struct LevelSetData
  {
    /// Degree p of the continuous Q_p elements (1 and 2 are instantiated).
    unsigned int degree = 2;
    /// Interface thickness eps of the profile phi = (1 - tanh(d/(2 eps)))/2
    /// in units of the node spacing h_min / p; at least 1.
    double interface_width = 1.0;
    /// Reinitialisation: pseudo-time steps after every time step (0: none).
    unsigned int reinitialization_steps = 2;
    /// Reinitialise after every this many time steps (>= 1).
    unsigned int reinitialization_interval = 1;
    /// Reinitialisation's normal diffusion: "explicit" (forward Euler) or
    /// "implicit" (one CG solve per pseudo-time step).
    std::string reinitialization_diffusion = "explicit";
    /// Pseudo-time step as a fraction of its limit: explicit diffusion,
    /// 2 (h_min/p)^2 / (dim c_p eps) (c_1 = 12, c_2 = 15); implicit, eps
    /// (half the linear bound of the explicit compression).
    double reinitialization_step = 0.5;
    /// Normals of the reinitialisation and the curvature: "level set"
    /// (grad phi / |grad phi|) or "profile distance" (-grad d / |grad d| of
    /// d = eps ln((1 - phi) / phi), smooth across the profile).
    std::string normals = "level set";
    /// After every step, shift the interface along its normal so that
    /// int phi dx keeps its value of set_signed_distance() (closed domains).
    bool volume_correction = false;
    /// Helmholtz filter length of the projected normals, in node spacings
    /// (0: no filter, and the reinitialisation takes the unprojected
    /// normals at the quadrature points; > 0: it takes the filtered ones).
    double normal_filter = 0;
    /// Helmholtz filter length of the projected curvature, in node spacings.
    double curvature_filter = 0;
    /// Interface refinement: cell layers added around the cells where the
    /// profile reaches 1e-4 (refined to the finest level) and 1e-6 (kept).
    unsigned int refinement_band_layers = 0;
    /// Relative residual of the mass-matrix solves (CG, Jacobi).
    double tolerance = 1e-12;

    void
    add_parameters(ParameterHandler &prm);

    /// Throws InputError naming the parameter in @p section.
    void
    check(const std::string &section) const;
  };
} // namespace MeltDEM::LevelSet

#endif

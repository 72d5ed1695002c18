#ifndef meltdem_dem_layer_analysis_h
#define meltdem_dem_layer_analysis_h

#include <meltdem/dem/particle_store.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

#include <mpi.h>

namespace MeltDEM::DEM
{
  /// Parameters of subsection "Layer analysis".
  struct LayerAnalysisData
  {
    bool   enabled      = false;
    double x_min        = 0; ///< analysed part of the track [m]
    double x_max        = 1;
    double layer_height = 1e-4; ///< the blade gap: top of the layer [m]
    double bin_width    = 1e-4; ///< profile bins along x [m]
    double resolution   = 5e-6; ///< sampling grid spacing [m]
    bool   plot = true; ///< PNG of the profile (needs python3-matplotlib)
    /// A measured packing fraction to print beside the layer's (0: none),
    /// its uncertainty and where it comes from.
    double      measured_packing     = 0;
    double      measured_uncertainty = 0;
    std::string measured_source;

    void
    add_parameters(ParameterHandler &prm);

    /**
     * With the analysis enabled: throw InputError naming the parameter of
     * @p section unless x_min < x_max, the layer height, bin width and
     * resolution are finite and > 0, and the sampling grid over the track
     * and the @p width across it (0 in 2D) has at most 2^31 points (one byte
     * each).
     */
    void
    check(const std::string &section, const double width) const;
  };

  /// Measures of a spread layer.
  struct LayerMetrics
  {
    double packing_fraction = 0; ///< solid fraction of the layer volume
    double mean_height =
      0; ///< of the top surface, averaged across the track [m]
    double height_deviation =
      0; ///< standard deviation of that height along the track [m]
    double       uncovered_fraction = 0; ///< of the substrate under the layer
    unsigned int particles = 0; ///< particles touching the layer volume
  };

  /**
   * The layer between the substrate (z = 0, 2D: y = 0) and the layer
   * height over x_min < x < x_max, sampled on a grid of spacing
   * 'resolution': the packing fraction (share of the layer volume inside
   * particles), the surface height of each column across the track (the
   * highest point of a particle above it, 0 where no particle covers it;
   * only particles that reach into the layer count), its mean and standard
   * deviation along the track, and the uncovered share of the substrate.
   * The profile (per bin along x: height, packing fraction, uncovered share)
   * goes to @p profile_csv. Collective; rank 0 gets the results.
   */
  template <int dim>
  LayerMetrics
  analyze_layer(const ParticleStore<dim> &particles,
                const LayerAnalysisData  &data,
                const double              width_lower,
                const double              width_upper,
                const std::string        &profile_csv,
                const MPI_Comm            comm);
} // namespace MeltDEM::DEM

#endif

#ifndef meltdem_dem_layer_density_h
#define meltdem_dem_layer_density_h

#include <meltdem/dem/particle_store.h>
#include <meltdem/dem/wall.h>
#include <meltdem/io/csv.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

#include <mpi.h>

namespace MeltDEM::DEM
{
  /**
   * Parameters of subsection "Layer density": the measures of a multi-layer
   * spreading rig as Gaboriault et al. (arXiv 2509.26402) define them. At
   * each measure time t_k the particle volume V_k over the measuring plate
   * (particles whose centre lies in x_min <= x <= x_max, counted whole) is
   * taken; t_0 follows the base (levelling) layer.
   */
  struct LayerDensityData
  {
    bool         enabled         = false;
    double       x_min           = 0; ///< measuring plate along the track [m]
    double       x_max           = 1;
    double       layer_thickness = 1e-4; ///< plate drop per layer [m]
    std::string  measure_times;          ///< t_0, t_1, ... [s]
    unsigned int plate_wall = 0;    ///< index of the measuring plate's wall
    double       resolution = 5e-6; ///< surface sampling grid spacing [m]
    bool         plot       = true; ///< PNG (needs python3-matplotlib)
    /// measured LRD_1, LRD_2, ... to print beside the run's (may be empty)
    std::string measured_densities;

    void
    add_parameters(ParameterHandler &prm);

    /**
     * With the measure enabled: throw InputError naming the parameter of
     * @p section unless x_min < x_max, thickness and resolution are > 0,
     * the plate wall exists (< @p n_walls), the measure times increase and
     * the surface grid over the plate and the @p width across it (0 in 2D)
     * has at most 2^28 columns. Returns the measure times.
     */
    std::vector<double>
    check(const std::string &section,
          const double       width,
          const unsigned int n_walls) const;

    /**
     * The values of 'measured densities' (each in (0, 1]); throws
     * InputError naming the parameter of @p section otherwise.
     */
    std::vector<double>
    measured(const std::string &section) const;
  };

  /// What is measured over the plate at one time.
  struct PlateMeasure
  {
    double       volume      = 0; ///< of the particles counted [m^3]
    double       mean_height = 0; ///< of the top surface (coordinate) [m]
    double       roughness   = 0; ///< rms deviation of that height [m]
    unsigned int particles   = 0;
  };

  /**
   * The particles over x_min <= x <= x_max (by centre): their volume, and
   * the top surface of the powder on a grid of spacing @p resolution over
   * the plate and across the (periodic) width [width_lower, width_upper]:
   * the highest particle point above each column, or the plate's top where
   * no particle covers it (the plate's signed distance at @p probe_height,
   * a height above the plate, subtracted from it). Heights are coordinates.
   * Collective; rank 0 gets the results.
   */
  template <int dim>
  PlateMeasure
  measure_plate(const ParticleStore<dim> &particles,
                const Wall<dim>          &plate,
                const double              x_min,
                const double              x_max,
                const double              width_lower,
                const double              width_upper,
                const double              resolution,
                const double              probe_height,
                const MPI_Comm            comm);

  /**
   * Measures the layers at the given times and writes layer_density.csv
   * (rank 0), one row per measure: the layer relative density LRD_k =
   * (V_k - V_{k-1}) / (thickness x plate area) and the cumulative density
   * (V_k - V_0) / (k thickness x plate area) of layers 1..k (both 0 for the
   * base row k = 0), with the surface height and roughness.
   */
  template <int dim>
  class LayerDensityMeter
  {
  public:
    /**
     * @param restart_time  resume the file of a run restarted at this time
     *   (rows measured later are dropped), or a negative value for a new run
     */
    LayerDensityMeter(const LayerDensityData    &data,
                      const std::vector<double> &times,
                      const std::string         &directory,
                      const double               width_lower,
                      const double               width_upper,
                      const double               probe_height,
                      const double               restart_time,
                      const MPI_Comm             comm);

    /// Whether a measure is due at time @p t after a step of @p dt.
    bool
    due(const double t, const double dt) const;

    /// Measure now and write the row; returns a line for the log.
    std::string
    measure(const ParticleStore<dim>                      &particles,
            const std::vector<std::unique_ptr<Wall<dim>>> &walls,
            const double                                   t);

    /// V_0 and the last V_k measured (on rank 0; empty before the first
    /// measure), for a checkpoint.
    std::vector<double>
    volumes() const;

    /// Take V_0 and the last V_k from a checkpoint's volumes() (exact, where
    /// the CSV read on a restart holds them rounded).
    void
    resume_volumes(const std::vector<double> &volumes);

    /// Write layer_density.png (rank 0); false if the plot failed.
    bool
    plot() const;

  private:
    LayerDensityData    data;
    std::vector<double> times;
    std::vector<double> measured; ///< LRD_1, LRD_2, ... measured
    double              width_lower, width_upper, probe_height;
    MPI_Comm            comm;
    std::string         csv_name;
    IO::CSVWriter       csv;
    unsigned int        next        = 0; ///< index of the next measure time
    double              base_volume = 0, last_volume = 0;
  };
} // namespace MeltDEM::DEM

#endif

#ifndef meltdem_dem_particle_insertion_h
#define meltdem_dem_particle_insertion_h

#include <meltdem/dem/contact_properties.h>
#include <meltdem/dem/domain_decomposition.h>
#include <meltdem/dem/wall.h>

#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <vector>

namespace MeltDEM::DEM
{
  /// A particle to insert, with where it came from (for error messages).
  template <int dim>
  struct ParticleSpec
  {
    Point<dim>         position;
    double             radius   = 0;
    double             density  = 0;
    unsigned int       material = 0;
    Tensor<1, dim>     velocity;
    AngularVector<dim> angular_velocity;
    std::string        origin; ///< e.g. "line 7 of 'bed.csv'"
  };

  /// Parameters of subsection "Insertion".
  struct InsertionData
  {
    std::string method = "none"; ///< none | csv | lattice | random
    std::string file;
    /// Largest overlap of two inserted particles (or a particle and a wall)
    /// accepted, as a fraction of the smaller radius.
    double overlap_tolerance = 0.01;
    // lattice
    std::string  lower            = "0, 0, 0";
    std::string  upper            = "1, 1, 1";
    double       spacing          = 0;
    double       radius           = 1e-3;
    double       density          = 0;
    unsigned int material         = 0;
    std::string  velocity         = "0, 0, 0";
    std::string  angular_velocity = "0, 0, 0";
    // random
    unsigned int count = 0; ///< particles per wave; 0: by volume fraction
    double       volume_fraction    = 0.3; ///< of the region, per wave
    unsigned int seed               = 1;
    unsigned int attempts           = 2000; ///< tries per particle
    std::string  distribution       = "uniform";
    double       min_diameter       = 1e-3;
    double       max_diameter       = 1e-3;
    double       mean_diameter      = 1e-3;
    double       diameter_deviation = 0;
    double       median_diameter    = 1e-3;
    double       log_deviation      = 0.1;
    std::string  diameters          = "0.001";
    std::string  fractions          = "1";
    std::string  fraction_basis     = "volume";
    unsigned int waves              = 1;
    double       wave_interval      = 0;

    void
    add_parameters(ParameterHandler &prm);
  };

  /**
   * Read particles from a CSV file whose header names the columns: x, y
   * (and z in 3D), radius; optional density (default: the material's),
   * material (default 0), vx, vy (vz), and wx, wy, wz (2D: w or wz). Throws
   * InputError naming the file, line and column for anything else.
   */
  template <int dim>
  std::vector<ParticleSpec<dim>>
  read_particles_csv(const std::string       &filename,
                     const ContactProperties &properties);

  /// Particles on a square/cubic lattice filling the box [lower, upper].
  template <int dim>
  std::vector<ParticleSpec<dim>>
  lattice_particles(const InsertionData     &data,
                    const ContactProperties &properties);

  /**
   * Refuse (InputError) particles whose centre is outside the domain, that
   * overlap each other (across periodic faces too) or a wall by more than
   * the tolerance, with the origin of each offending particle in the
   * message. O(N) by binning.
   */
  template <int dim>
  void
  check_insertion(const std::vector<ParticleSpec<dim>>          &particles,
                  const std::vector<std::unique_ptr<Wall<dim>>> &walls,
                  const DomainGeometry<dim>                     &domain,
                  const double overlap_tolerance);
} // namespace MeltDEM::DEM

#endif

#ifndef meltdem_dem_particle_store_h
#define meltdem_dem_particle_store_h

#include <meltdem/core/rigid_body.h>

#include <cstdint>
#include <vector>

namespace MeltDEM::DEM
{
  /// Global particle id, unique over all ranks and the whole run.
  using ParticleId = BodyId;

  /**
   * The particles of one rank, laid out for the contact loops: one array per
   * quantity (structure of arrays). Indices [0, n_owned()) are the particles
   * this rank integrates, [n_owned(), size()) ghosts (copies of particles
   * owned elsewhere, or periodic images) that only act as contact partners.
   * Indices change when the store is sorted; ids do not.
   *
   * Mass and moment of inertia: a sphere, m = 4/3 pi R^3 rho, I = 2/5 m R^2;
   * in 2D a disk of thickness h, m = pi R^2 h rho, I = 1/2 m R^2.
   */
  template <int dim>
  class ParticleStore
  {
  public:
    using Vector = Tensor<1, dim>;
    using Axial  = AngularVector<dim>;

    /// @param disk_thickness  h of the 2D disks [m]; 0: the disk diameter.
    explicit ParticleStore(const double disk_thickness = 0);

    /// Add an owned particle. Only allowed while there are no ghosts.
    unsigned int
    add(const ParticleId   id,
        const Point<dim>  &position,
        const double       radius,
        const double       density,
        const unsigned int material,
        const Vector      &velocity         = Vector(),
        const Axial       &angular_velocity = Axial());

    /// Add an owned particle from its stored state (migration, restart).
    unsigned int
    add_state(const ParticleId    id,
              const Point<dim>   &position,
              const double        radius,
              const double        inverse_mass,
              const double        inverse_inertia,
              const std::uint32_t material);

    /// Append a ghost of a particle owned by another rank; its kinematic
    /// state is set by the caller.
    unsigned int
    add_ghost_state(const ParticleId    id,
                    const double        radius,
                    const double        inverse_mass,
                    const double        inverse_inertia,
                    const std::uint32_t material);

    /// Append a ghost: a copy of owned particle @p source with its position
    /// shifted by @p shift (periodic image). Returns its index.
    unsigned int
    add_ghost_copy(const unsigned int source, const Vector &shift);

    /// Drop all ghosts.
    void
    clear_ghosts();

    /// Reorder the owned particles: new index k holds old index
    /// new_to_old[k]; particles not listed are dropped. No ghosts may exist.
    void
    permute(const std::vector<unsigned int> &new_to_old);

    /// Remove the owned particles flagged in @p remove (size n_owned()).
    void
    remove(const std::vector<bool> &remove);

    unsigned int
    n_owned() const
    {
      return owned;
    }

    unsigned int
    size() const
    {
      return id.size();
    }

    double
    mass(const unsigned int i) const
    {
      return 1. / inverse_mass[i];
    }

    double
    moment_of_inertia(const unsigned int i) const
    {
      return 1. / inverse_inertia[i];
    }

    double
    density(const unsigned int i) const;

    double
    disk_thickness() const
    {
      return thickness;
    }

    /// Index of the owned particle with @p id, or -1: one probe of a hash
    /// table of the owned ids on average, kept current by every change of
    /// the owned particles (add, permute, remove).
    int
    find(const ParticleId id) const;

    // Per-particle arrays, all of length size().
    std::vector<ParticleId>    id;
    std::vector<Point<dim>>    position;
    std::vector<double>        radius;
    std::vector<double>        inverse_mass;
    std::vector<double>        inverse_inertia;
    std::vector<std::uint32_t> material;
    /// v(t); between the two half steps of velocity Verlet v(t + dt/2).
    std::vector<Vector> velocity;
    std::vector<Axial>  angular_velocity;
    /// v(t + dt) predicted from the half step, v(t + dt/2) + dt/2 a(t): the
    /// velocity the dashpots see while the forces at t + dt are computed.
    std::vector<Vector> predicted_velocity;
    std::vector<Axial>  predicted_angular_velocity;
    /// Contact and external loads of the last force evaluation (no gravity).
    std::vector<Vector> force;
    std::vector<Axial>  torque;
    /// For a ghost: the owned index it copies, or -1 if owned elsewhere.
    std::vector<int> ghost_source;

  private:
    double       thickness;
    unsigned int owned = 0;
    /// Open addressing table of the owned particles: slot s holds index + 1
    /// (0: empty); its size is a power of two, at least twice n_owned().
    std::vector<unsigned int> id_slots;

    /// First slot of @p key's probe sequence (Fibonacci hashing).
    std::size_t
    home_slot(const ParticleId key) const
    {
      return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >>
                                      (64 - slot_bits)) &
             (id_slots.size() - 1);
    }
    unsigned int slot_bits = 0;

    /// Enter owned particle @p i (< n_owned()); grows the table when it is
    /// half full.
    void
    index_id(const unsigned int i);

    /// Rebuild the table for the owned particles.
    void
    rebuild_id_index();

    void
    resize(const std::size_t n);

    template <typename T>
    static void
    apply_permutation(std::vector<T>                  &data,
                      const std::vector<unsigned int> &new_to_old);
  };
} // namespace MeltDEM::DEM

#endif

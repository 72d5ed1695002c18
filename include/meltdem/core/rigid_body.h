#ifndef meltdem_core_rigid_body_h
#define meltdem_core_rigid_body_h

#include <meltdem/core/tensor_utilities.h>

#include <cstdint>

namespace MeltDEM
{
  /// Global id of a rigid body (a DEM particle, a flow obstacle), unique over
  /// all ranks and the whole run.
  using BodyId = std::uint64_t;

  /**
   * State of one rigid sphere (a disk in 2D) as the flow sees it and the DEM
   * hands it over: what goes from the particles to the mesh each step.
   */
  template <int dim>
  struct RigidBodyState
  {
    BodyId             id = 0;
    Point<dim>         centre;           ///< [m]
    double             radius = 0;       ///< [m]
    Tensor<1, dim>     velocity;         ///< of the centre [m/s]
    AngularVector<dim> angular_velocity; ///< [1/s] (about z in 2D)

    /// Rigid-body velocity v + omega x (x - c) [m/s] at @p x.
    Tensor<1, dim>
    velocity_at(const Point<dim> &x) const
    {
      Tensor<1, dim>       v = velocity;
      const Tensor<1, dim> r = x - centre;
      if constexpr (dim == 2)
        {
          v[0] -= angular_velocity[0] * r[1];
          v[1] += angular_velocity[0] * r[0];
        }
      else
        v += cross_product_3d(angular_velocity, r);
      return v;
    }

    /// For deal.II's MPI utilities (boost serialization).
    template <class Archive>
    void
    serialize(Archive &archive, const unsigned int)
    {
      archive &id &centre &radius &velocity &angular_velocity;
    }
  };

  /**
   * A force [N] and a torque about the centre [N m] on one rigid body; in 2D
   * per unit depth ([N/m], [N]). What the flow returns for each obstacle and
   * what an outside model adds to a DEM particle.
   */
  template <int dim>
  struct RigidBodyLoad
  {
    Tensor<1, dim>     force;
    AngularVector<dim> torque;

    RigidBodyLoad &
    operator+=(const RigidBodyLoad &other)
    {
      force += other.force;
      torque += other.torque;
      return *this;
    }

    /// For deal.II's MPI utilities (boost serialization).
    template <class Archive>
    void
    serialize(Archive &archive, const unsigned int)
    {
      archive &force &torque;
    }
  };
} // namespace MeltDEM

#endif

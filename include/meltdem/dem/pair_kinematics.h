#ifndef meltdem_dem_pair_kinematics_h
#define meltdem_dem_pair_kinematics_h

#include <meltdem/core/tensor_utilities.h>

namespace MeltDEM::DEM
{
  /**
   * The state of one particle that the pair kernel reads, packed into one
   * record of five 32-byte slots (2.5 cache lines) so that a contact
   * partner costs one memory stream instead of eight: slot 0 position and
   * radius, 1 predicted velocity and inverse mass, 2 predicted angular
   * velocity and inverse moment of inertia, 3 mid-step velocity, 4 mid-step
   * angular velocity. Components beyond dim (or the axial dimension) are 0.
   * ParticleStore::kinematics holds one per particle; it is the only home of
   * the predicted velocities, the other fields are copies.
   */
  struct alignas(32) PairKinematics
  {
    double slot[5][4];
  };

  /// Write one record; the unused components become 0.
  template <int dim>
  inline void
  set_pair_kinematics(PairKinematics           &k,
                      const Point<dim>         &position,
                      const double              radius,
                      const Tensor<1, dim>     &predicted_velocity,
                      const double              inverse_mass,
                      const AngularVector<dim> &predicted_angular_velocity,
                      const double              inverse_inertia,
                      const Tensor<1, dim>     &velocity,
                      const AngularVector<dim> &angular_velocity)
  {
    for (int s = 0; s < 5; ++s)
      for (int d = 0; d < 4; ++d)
        k.slot[s][d] = 0;
    for (int d = 0; d < dim; ++d)
      {
        k.slot[0][d] = position[d];
        k.slot[1][d] = predicted_velocity[d];
        k.slot[3][d] = velocity[d];
      }
    for (int d = 0; d < axial_dim<dim>; ++d)
      {
        k.slot[2][d] = predicted_angular_velocity[d];
        k.slot[4][d] = angular_velocity[d];
      }
    k.slot[0][3] = radius;
    k.slot[1][3] = inverse_mass;
    k.slot[2][3] = inverse_inertia;
  }
} // namespace MeltDEM::DEM

#endif

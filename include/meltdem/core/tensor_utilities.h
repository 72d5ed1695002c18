#ifndef meltdem_core_tensor_utilities_h
#define meltdem_core_tensor_utilities_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

namespace MeltDEM
{
  using namespace dealii;

  /// Number of components of an axial vector (angular velocity, torque):
  /// one in 2D (the out-of-plane component), three in 3D.
  template <int dim>
  constexpr int axial_dim = (dim == 2 ? 1 : 3);

  /// Angular velocity or torque in @p dim space dimensions.
  template <int dim>
  using AngularVector = Tensor<1, axial_dim<dim>, double>;

  /// Cross product of an axial vector with a vector: w x r.
  template <int dim>
  inline Tensor<1, dim>
  cross(const AngularVector<dim> &w, const Tensor<1, dim> &r)
  {
    Tensor<1, dim> result;
    if constexpr (dim == 2)
      {
        result[0] = -w[0] * r[1];
        result[1] = w[0] * r[0];
      }
    else
      {
        result[0] = w[1] * r[2] - w[2] * r[1];
        result[1] = w[2] * r[0] - w[0] * r[2];
        result[2] = w[0] * r[1] - w[1] * r[0];
      }
    return result;
  }

  /// Cross product of two vectors, an axial vector: a x b.
  template <int dim>
  inline AngularVector<dim>
  cross(const Tensor<1, dim> &a, const Tensor<1, dim> &b)
  {
    AngularVector<dim> result;
    if constexpr (dim == 2)
      result[0] = a[0] * b[1] - a[1] * b[0];
    else
      {
        result[0] = a[1] * b[2] - a[2] * b[1];
        result[1] = a[2] * b[0] - a[0] * b[2];
        result[2] = a[0] * b[1] - a[1] * b[0];
      }
    return result;
  }

  /// Part of an axial vector @p w tangential to the plane of unit normal
  /// @p n, w - (w.n) n. In 2D every axial vector is normal to the plane of
  /// motion and therefore tangential to every contact plane.
  template <int dim>
  inline AngularVector<dim>
  tangential_part(const AngularVector<dim> &w, const Tensor<1, dim> &n)
  {
    if constexpr (dim == 2)
      {
        (void)n;
        return w;
      }
    else
      return w - (w * n) * n;
  }

  /// Embed a vector (2 or 3 components) or a 2D axial vector (1 component,
  /// the z component) in 3D, for output.
  template <int n>
  inline Tensor<1, 3>
  to_3d(const Tensor<1, n> &v)
  {
    Tensor<1, 3> r;
    if constexpr (n == 1)
      r[2] = v[0];
    else
      for (int d = 0; d < n; ++d)
        r[d] = v[d];
    return r;
  }
} // namespace MeltDEM

#endif

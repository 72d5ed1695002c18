#ifndef meltdem_level_set_shapes_h
#define meltdem_level_set_shapes_h

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>

#include <algorithm>
#include <cmath>

namespace MeltDEM::LevelSet
{
  using namespace dealii;

  /// Signed distance of a ball (negative inside).
  template <int dim>
  class BallDistance : public Function<dim>
  {
  public:
    BallDistance(const Point<dim> &c, const double R)
      : c(c)
      , R(R)
    {
    }
    double
    value(const Point<dim> &x, const unsigned int) const override
    {
      return x.distance(c) - R;
    }

  private:
    const Point<dim> c;
    const double     R;
  };

  /// Zalesak's slotted disk: max(d_disk, -d_slot), the slot a rectangle of
  /// the given width from below the disk up to its bottom plus the depth.
  template <int dim>
  class SlottedDiskDistance : public Function<dim>
  {
  public:
    SlottedDiskDistance(const Point<dim> &c,
                        const double      R,
                        const double      width,
                        const double      depth)
      : c(c)
      , R(R)
      , width(width)
      , depth(depth)
    {
    }
    double
    value(const Point<dim> &x, const unsigned int) const override
    {
      const double disk = x.distance(c) - R;
      // the slot: |x - c_x| < w/2, c_y - 2R < y < c_y - R + depth
      const double y_lo = c[1] - 2 * R, y_hi = c[1] - R + depth;
      const double qx = std::abs(x[0] - c[0]) - 0.5 * width;
      const double qy =
        std::abs(x[1] - 0.5 * (y_lo + y_hi)) - 0.5 * (y_hi - y_lo);
      const double outside = std::hypot(std::max(qx, 0.), std::max(qy, 0.));
      const double slot    = outside + std::min(std::max(qx, qy), 0.);
      return std::max(disk, -slot);
    }

  private:
    const Point<dim> c;
    const double     R, width, depth;
  };
} // namespace MeltDEM::LevelSet

#endif

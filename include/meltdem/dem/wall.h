#ifndef meltdem_dem_wall_h
#define meltdem_dem_wall_h

#include <meltdem/core/tensor_utilities.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace MeltDEM::DEM
{
  /// One interval of a wall's motion: constant translation velocity and
  /// angular velocity (about the wall's moving centre) for start <= t < end.
  template <int dim>
  struct MotionSegment
  {
    double             start = 0;
    double             end   = std::numeric_limits<double>::infinity();
    Tensor<1, dim>     velocity;
    AngularVector<dim> angular_velocity;

    bool
    is_moving() const
    {
      return velocity.norm() > 0 || angular_velocity.norm() > 0;
    }
  };

  /// Prescribed rigid motion of a wall: a sequence of segments in time order
  /// (not overlapping; at rest between them and after the last), the
  /// rotation about a centre that moves with the translation.
  template <int dim>
  struct WallMotion
  {
    Point<dim>                      rotation_center;
    std::vector<MotionSegment<dim>> segments;

    /// One segment: @p velocity and @p angular_velocity from @p start to
    /// @p end.
    static WallMotion
    constant(const Tensor<1, dim>     &velocity,
             const AngularVector<dim> &angular_velocity = {},
             const double              start            = 0,
             const double      end = std::numeric_limits<double>::infinity(),
             const Point<dim> &rotation_center = {})
    {
      WallMotion m;
      m.rotation_center = rotation_center;
      m.segments.push_back({start, end, velocity, angular_velocity});
      return m;
    }

    bool
    is_moving() const
    {
      for (const auto &s : segments)
        if (s.is_moving())
          return true;
      return false;
    }

    bool
    rotates() const
    {
      for (const auto &s : segments)
        if (s.angular_velocity.norm() > 0)
          return true;
      return false;
    }

    /// Largest speed of a wall point within @p reach of the centre [m/s].
    double
    max_speed(const double reach) const
    {
      double v = 0;
      for (const auto &s : segments)
        v = std::max(v, s.velocity.norm() + s.angular_velocity.norm() * reach);
      return v;
    }
  };

  /**
   * A wall given by a signed distance function phi: negative inside the
   * wall, positive where particles live, grad phi the outward unit normal.
   * A particle of radius R at x touches the wall with overlap R - phi(x).
   * Derived classes define phi in the wall's reference frame; this class
   * applies the prescribed motion: phi(x, t) = phi_ref(c + Q^T (x - c - D)),
   * with D(t) the translation and Q(t) the rotation about the centre c.
   */
  template <int dim>
  class Wall
  {
  public:
    Wall(const unsigned int material, const WallMotion<dim> &motion);
    virtual ~Wall() = default;

    /// Move the wall to time @p t.
    void
    set_time(const double t);

    /// phi at @p x for the current time; @p normal receives grad phi.
    double
    distance(const Point<dim> &x, Tensor<1, dim> &normal) const
    {
      if (!moved)
        return reference_distance(x, normal);
      const Point<dim> x_ref =
        motion.rotation_center + transpose(rotation) * (x - current_center());
      Tensor<1, dim> reference_normal;
      const double   phi = reference_distance(x_ref, reference_normal);
      normal             = rotation * reference_normal;
      return phi;
    }

    /// Velocity of the wall's material point at @p x [m/s].
    Tensor<1, dim>
    velocity_at(const Point<dim> &x) const
    {
      if (!in_motion)
        return Tensor<1, dim>();
      return current_velocity +
             cross<dim>(current_angular_velocity, x - current_center());
    }

    /// Angular velocity of the wall now.
    AngularVector<dim>
    angular_velocity() const
    {
      return in_motion ? current_angular_velocity : AngularVector<dim>();
    }

    bool
    is_moving() const
    {
      return motion.is_moving();
    }

    const WallMotion<dim> &
    get_motion() const
    {
      return motion;
    }

    /// Distance travelled by the translation and angle turned since t = 0.
    double
    travelled_distance() const
    {
      return path;
    }
    double
    turned_angle() const
    {
      return angle;
    }

    /// Centre of rotation at the current time (moves with the wall).
    Point<dim>
    current_center() const
    {
      return motion.rotation_center + translation;
    }

    /// Material index of the wall.
    unsigned int
    material() const
    {
      return material_id;
    }

    /// Human readable description (type and geometry), for the log.
    virtual std::string
    description() const = 0;

  protected:
    /// phi in the reference frame and its gradient (unit outward normal).
    virtual double
    reference_distance(const Point<dim> &x, Tensor<1, dim> &normal) const = 0;

    /// Hook for walls whose shape itself depends on time.
    virtual void
    update_shape(const double /*t*/)
    {
    }

  private:
    unsigned int    material_id;
    WallMotion<dim> motion;
    Tensor<1, dim>  translation;
    Tensor<2, dim>  rotation;
    double          path      = 0;
    double          angle     = 0;
    bool            moved     = false;
    bool            in_motion = false;
    /// of the segment active now (valid while in_motion)
    Tensor<1, dim>     current_velocity;
    AngularVector<dim> current_angular_velocity;
  };

  /// phi = (x - p) . n, n the unit normal pointing to the particles.
  template <int dim>
  class PlaneWall : public Wall<dim>
  {
  public:
    PlaneWall(const Point<dim>      &point,
              const Tensor<1, dim>  &normal,
              const unsigned int     material,
              const WallMotion<dim> &motion = {});
    std::string
    description() const override;

  protected:
    double
    reference_distance(const Point<dim> &x,
                       Tensor<1, dim>   &normal) const override;

  private:
    Point<dim>     point;
    Tensor<1, dim> unit_normal;
  };

  /// Which side of a closed surface the particles live on.
  enum class WallSide
  {
    inside,
    outside
  };

  /// Axis-aligned box: a container (particles inside) or an obstacle.
  template <int dim>
  class BoxWall : public Wall<dim>
  {
  public:
    BoxWall(const Point<dim>      &lower,
            const Point<dim>      &upper,
            const WallSide         side,
            const unsigned int     material,
            const WallMotion<dim> &motion = {});
    std::string
    description() const override;

  protected:
    double
    reference_distance(const Point<dim> &x,
                       Tensor<1, dim>   &normal) const override;

  private:
    Point<dim>     center;
    Tensor<1, dim> half_size;
    WallSide       side;
  };

  /// Infinite circular cylinder (a circle in 2D), container or obstacle.
  template <int dim>
  class CylinderWall : public Wall<dim>
  {
  public:
    CylinderWall(const Point<dim>      &point_on_axis,
                 const Tensor<1, dim>  &axis,
                 const double           radius,
                 const WallSide         side,
                 const unsigned int     material,
                 const WallMotion<dim> &motion = {});
    std::string
    description() const override;

  protected:
    double
    reference_distance(const Point<dim> &x,
                       Tensor<1, dim>   &normal) const override;

  private:
    Point<dim>     point;
    Tensor<1, dim> axis;
    double         radius;
    WallSide       side;
  };

  /// Sphere (a circle in 2D), container or obstacle.
  template <int dim>
  class SphereWall : public Wall<dim>
  {
  public:
    SphereWall(const Point<dim>      &center,
               const double           radius,
               const WallSide         side,
               const unsigned int     material,
               const WallMotion<dim> &motion = {});
    std::string
    description() const override;

  protected:
    double
    reference_distance(const Point<dim> &x,
                       Tensor<1, dim>   &normal) const override;

  private:
    Point<dim> center;
    double     radius;
    WallSide   side;
  };

  /**
   * A wall from a user expression phi(x, y[, z], t) (muParser syntax), which
   * must be a signed distance (|grad phi| = 1 near the particles) for the
   * overlap to mean a length; the normal is its gradient by central
   * differences of step h, normalised.
   */
  template <int dim>
  class ExpressionWall : public Wall<dim>
  {
  public:
    ExpressionWall(const std::string     &expression,
                   const double           step,
                   const unsigned int     material,
                   const WallMotion<dim> &motion = {});
    std::string
    description() const override;

  protected:
    double
    reference_distance(const Point<dim> &x,
                       Tensor<1, dim>   &normal) const override;

    void
    update_shape(const double t) override;

  private:
    std::string                          text;
    double                               h;
    std::unique_ptr<FunctionParser<dim>> function;
  };

  /**
   * Parameters of one wall, in subsection "Walls/wall N".
   */
  struct WallData
  {
    std::string  type             = "plane";
    unsigned int material         = 0;
    std::string  side             = "inside";
    std::string  point            = "0, 0, 0";
    std::string  normal           = "0, 0, 1";
    std::string  lower            = "0, 0, 0";
    std::string  upper            = "1, 1, 1";
    std::string  center           = "0, 0, 0";
    std::string  axis             = "0, 0, 1";
    double       radius           = 1;
    std::string  expression       = "z";
    double       step             = 1e-7;
    std::string  velocity         = "0, 0, 0";
    std::string  angular_velocity = "0, 0, 0";
    std::string  rotation_center  = "0, 0, 0";
    double       motion_start     = 0;
    double       motion_end       = 1e300;
    std::string  motion_segments;

    void
    add_parameters(ParameterHandler &prm);

    /// Build the wall; throws InputError naming @p section for bad values.
    template <int dim>
    std::unique_ptr<Wall<dim>>
    create(const std::string &section, const unsigned int n_materials) const;
  };
} // namespace MeltDEM::DEM

#endif

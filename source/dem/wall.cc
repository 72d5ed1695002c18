#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/dem/wall.h>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace MeltDEM::DEM
{
  namespace
  {
    template <int dim>
    Tensor<2, dim>
    rotation_matrix(const AngularVector<dim> &omega, const double tau)
    {
      Tensor<2, dim> q;
      if constexpr (dim == 2)
        {
          const double theta = omega[0] * tau;
          q[0][0]            = std::cos(theta);
          q[0][1]            = -std::sin(theta);
          q[1][0]            = std::sin(theta);
          q[1][1]            = std::cos(theta);
        }
      else
        {
          const double rate  = omega.norm();
          const double theta = rate * tau;
          for (int d = 0; d < 3; ++d)
            q[d][d] = 1;
          if (theta == 0)
            return q;
          const Tensor<1, 3> k = omega / rate;
          const double       c = std::cos(theta), s = std::sin(theta);
          // Rodrigues: Q = c I + s [k]x + (1 - c) k k^T
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
              q[a][b] = (a == b ? c : 0.) + (1 - c) * k[a] * k[b];
          q[0][1] -= s * k[2];
          q[0][2] += s * k[1];
          q[1][0] += s * k[2];
          q[1][2] -= s * k[0];
          q[2][0] -= s * k[1];
          q[2][1] += s * k[0];
        }
      return q;
    }

    template <int dim>
    std::string
    format(const Tensor<1, dim> &v)
    {
      std::ostringstream s;
      s << "(";
      for (int d = 0; d < dim; ++d)
        s << (d ? ", " : "") << v[d];
      s << ")";
      return s.str();
    }

    std::string
    side_name(const WallSide side)
    {
      return side == WallSide::inside ? "particles inside" :
                                        "particles outside";
    }
  } // namespace



  template <int dim>
  Wall<dim>::Wall(const unsigned int material, const WallMotion<dim> &motion)
    : material_id(material)
    , motion(motion)
    , rotation(unit_symmetric_tensor<dim>())
  {
  }



  template <int dim>
  void
  Wall<dim>::set_time(const double t)
  {
    // the segments in time order: translations add up, rotations compose
    translation = Tensor<1, dim>();
    rotation    = unit_symmetric_tensor<dim>();
    path        = 0;
    angle       = 0;
    in_motion   = false;
    for (const MotionSegment<dim> &s : motion.segments)
      {
        if (t <= s.start)
          break;
        const double tau = std::min(t, s.end) - s.start;
        translation += tau * s.velocity;
        path += tau * s.velocity.norm();
        if (s.angular_velocity.norm() > 0)
          {
            angle += tau * s.angular_velocity.norm();
            rotation = rotation_matrix<dim>(s.angular_velocity, tau) * rotation;
          }
        if (t < s.end && s.is_moving())
          {
            in_motion                = true;
            current_velocity         = s.velocity;
            current_angular_velocity = s.angular_velocity;
          }
      }
    moved = (path > 0 || angle > 0);
    update_shape(t);
  }



  template <int dim>
  PlaneWall<dim>::PlaneWall(const Point<dim>      &point,
                            const Tensor<1, dim>  &normal,
                            const unsigned int     material,
                            const WallMotion<dim> &motion)
    : Wall<dim>(material, motion)
    , point(point)
    , unit_normal(normal / normal.norm())
  {
  }



  template <int dim>
  double
  PlaneWall<dim>::reference_distance(const Point<dim> &x,
                                     Tensor<1, dim>   &normal) const
  {
    normal = unit_normal;
    return (x - point) * unit_normal;
  }



  template <int dim>
  std::string
  PlaneWall<dim>::description() const
  {
    return "plane through " + format<dim>(point) + ", normal " +
           format<dim>(unit_normal);
  }



  template <int dim>
  BoxWall<dim>::BoxWall(const Point<dim>      &lower,
                        const Point<dim>      &upper,
                        const WallSide         side,
                        const unsigned int     material,
                        const WallMotion<dim> &motion)
    : Wall<dim>(material, motion)
    , center(0.5 * (lower + upper))
    , half_size(0.5 * (upper - lower))
    , side(side)
  {
  }



  template <int dim>
  double
  BoxWall<dim>::reference_distance(const Point<dim> &x,
                                   Tensor<1, dim>   &normal) const
  {
    Tensor<1, dim> q, sign;
    for (int d = 0; d < dim; ++d)
      {
        sign[d] = (x[d] >= center[d]) ? 1. : -1.;
        q[d]    = std::abs(x[d] - center[d]) - half_size[d];
      }
    double outside2 = 0;
    int    largest  = 0;
    for (int d = 0; d < dim; ++d)
      {
        outside2 += std::max(q[d], 0.) * std::max(q[d], 0.);
        if (q[d] > q[largest])
          largest = d;
      }
    double sdf;
    normal = Tensor<1, dim>();
    if (outside2 > 0)
      {
        sdf = std::sqrt(outside2);
        for (int d = 0; d < dim; ++d)
          normal[d] = std::max(q[d], 0.) * sign[d] / sdf;
      }
    else
      {
        sdf             = q[largest];
        normal[largest] = sign[largest];
      }
    if (side == WallSide::inside)
      {
        normal = -normal;
        return -sdf;
      }
    return sdf;
  }



  template <int dim>
  std::string
  BoxWall<dim>::description() const
  {
    return "box " + format<dim>(center - half_size) + " - " +
           format<dim>(center + half_size) + ", " + side_name(side);
  }



  template <int dim>
  CylinderWall<dim>::CylinderWall(const Point<dim>      &point_on_axis,
                                  const Tensor<1, dim>  &axis_direction,
                                  const double           radius,
                                  const WallSide         side,
                                  const unsigned int     material,
                                  const WallMotion<dim> &motion)
    : Wall<dim>(material, motion)
    , point(point_on_axis)
    , axis(axis_direction / axis_direction.norm())
    , radius(radius)
    , side(side)
  {
  }



  template <int dim>
  double
  CylinderWall<dim>::reference_distance(const Point<dim> &x,
                                        Tensor<1, dim>   &normal) const
  {
    Tensor<1, dim> r = x - point;
    if constexpr (dim == 3)
      r -= (r * axis) * axis;
    const double distance = r.norm();
    if (distance > 0)
      normal = r / distance;
    else
      {
        // on the axis: any radial direction
        normal      = Tensor<1, dim>();
        const int d = (dim == 3 && std::abs(axis[0]) > 0.9) ? 1 : 0;
        normal[d]   = 1;
        if constexpr (dim == 3)
          {
            normal -= (normal * axis) * axis;
            normal /= normal.norm();
          }
      }
    if (side == WallSide::inside)
      {
        normal = -normal;
        return radius - distance;
      }
    return distance - radius;
  }



  template <int dim>
  std::string
  CylinderWall<dim>::description() const
  {
    // in 2D a circle: the axis is the plane's normal
    return (dim == 2 ? "cylinder (circle) through " + format<dim>(point) :
                       "cylinder through " + format<dim>(point) + ", axis " +
                         format<dim>(axis)) +
           ", radius " + MeltDEM::to_string(radius) + ", " + side_name(side);
  }



  template <int dim>
  SphereWall<dim>::SphereWall(const Point<dim>      &center,
                              const double           radius,
                              const WallSide         side,
                              const unsigned int     material,
                              const WallMotion<dim> &motion)
    : Wall<dim>(material, motion)
    , center(center)
    , radius(radius)
    , side(side)
  {
  }



  template <int dim>
  double
  SphereWall<dim>::reference_distance(const Point<dim> &x,
                                      Tensor<1, dim>   &normal) const
  {
    const Tensor<1, dim> r        = x - center;
    const double         distance = r.norm();
    normal                        = Tensor<1, dim>();
    if (distance > 0)
      normal = r / distance;
    else
      normal[0] = 1;
    if (side == WallSide::inside)
      {
        normal = -normal;
        return radius - distance;
      }
    return distance - radius;
  }



  template <int dim>
  std::string
  SphereWall<dim>::description() const
  {
    return "sphere at " + format<dim>(center) + ", radius " +
           MeltDEM::to_string(radius) + ", " + side_name(side);
  }



  template <int dim>
  ExpressionWall<dim>::ExpressionWall(const std::string     &expression,
                                      const double           step,
                                      const unsigned int     material,
                                      const WallMotion<dim> &motion)
    : Wall<dim>(material, motion)
    , text(expression)
    , h(step)
    , function(std::make_unique<FunctionParser<dim>>(1, 0., step))
  {
    const std::string             variables = dim == 3 ? "x,y,z,t" : "x,y,t";
    std::map<std::string, double> constants = {{"pi", M_PI}};
    function->initialize(variables, expression, constants, true);
  }



  template <int dim>
  void
  ExpressionWall<dim>::update_shape(const double t)
  {
    function->set_time(t);
  }



  template <int dim>
  double
  ExpressionWall<dim>::reference_distance(const Point<dim> &x,
                                          Tensor<1, dim>   &normal) const
  {
    for (int d = 0; d < dim; ++d)
      {
        Point<dim> plus = x, minus = x;
        plus[d] += h;
        minus[d] -= h;
        normal[d] = (function->value(plus) - function->value(minus)) / (2 * h);
      }
    const double length = normal.norm();
    if (length > 0)
      normal /= length;
    return function->value(x);
  }



  template <int dim>
  std::string
  ExpressionWall<dim>::description() const
  {
    return "expression phi = " + text;
  }



  void
  WallData::add_parameters(ParameterHandler &prm)
  {
    prm.add_parameter("type",
                      type,
                      "Shape of the signed distance function: plane, box, "
                      "cylinder, sphere or expression.",
                      Patterns::Selection(
                        "plane|box|cylinder|sphere|expression"));
    prm.add_parameter("material", material, "Index of the wall's material.");
    prm.add_parameter("side",
                      side,
                      "box, cylinder, sphere: whether the particles live "
                      "inside (a container) or outside (an obstacle).",
                      Patterns::Selection("inside|outside"));
    prm.add_parameter("point",
                      point,
                      "plane: a point on it; cylinder: a point on the axis.",
                      vector_pattern());
    prm.add_parameter("normal",
                      normal,
                      "plane: normal pointing towards the particles.",
                      vector_pattern());
    prm.add_parameter("lower corner",
                      lower,
                      "box: lower corner.",
                      vector_pattern());
    prm.add_parameter("upper corner",
                      upper,
                      "box: upper corner.",
                      vector_pattern());
    prm.add_parameter("center", center, "sphere: centre.", vector_pattern());
    prm.add_parameter("axis",
                      axis,
                      "cylinder: axis direction (3D; in 2D the cylinder is "
                      "a circle in the plane and this is ignored).",
                      vector_pattern());
    prm.add_parameter("radius", radius, "cylinder, sphere: radius [m], > 0.");
    prm.add_parameter(
      "expression",
      expression,
      "expression: signed distance phi(x, y, z, t) (2D: x, y, "
      "t), positive where the particles live, muParser syntax.");
    prm.add_parameter("finite difference step",
                      step,
                      "expression: step [m] of the central differences that "
                      "give the normal.");
    prm.add_parameter("velocity",
                      velocity,
                      "Translation velocity [m/s] during the motion interval.",
                      vector_pattern());
    prm.add_parameter("angular velocity",
                      angular_velocity,
                      "Angular velocity [rad/s] about the rotation centre "
                      "(2D: one value) during the motion interval.",
                      vector_pattern());
    prm.add_parameter("rotation center",
                      rotation_center,
                      "Centre of the rotation at t = 0 (it moves with the "
                      "translation).",
                      vector_pattern());
    prm.add_parameter("motion start", motion_start, "Motion starts at [s].");
    prm.add_parameter("motion end", motion_end, "Motion ends at [s].");
    prm.add_parameter(
      "motion segments",
      motion_segments,
      "Instead of velocity, angular velocity and motion start/end: a "
      "sequence of motions 'start, end : velocity [: angular velocity]' "
      "separated by ';', in time order and not overlapping, e.g. "
      "'0, 0.1 : 0.1, 0, 0; 0.1, 0.12 : 0, 0, 0.05'; the wall rests between "
      "them and after the last.");
  }



  namespace
  {
    /// The segments of 'motion segments' (see WallData::add_parameters()).
    template <int dim>
    std::vector<MotionSegment<dim>>
    parse_motion_segments(const std::string &text, const std::string &name)
    {
      const std::string where = "parameter '" + name + "'";
      const std::string allowed =
        "segments 'start, end : velocity [: angular velocity]' separated by "
        "';', start < end, each starting at or after the previous end";
      std::vector<MotionSegment<dim>> segments;
      for (const std::string &item : Utilities::split_string_list(text, ';'))
        {
          const std::vector<std::string> parts =
            Utilities::split_string_list(item, ':');
          const std::string label = "segment " +
                                    std::to_string(segments.size() + 1) + " '" +
                                    item + "'";
          check_input(parts.size() == 2 || parts.size() == 3,
                      where,
                      label + " does not have 2 or 3 parts separated by ':'",
                      allowed);
          const std::vector<std::string> times =
            Utilities::split_string_list(parts[0], ',');
          MotionSegment<dim> s;
          const bool         numbers = times.size() == 2;
          if (numbers)
            {
              s.start = to_number(times[0]);
              s.end   = to_number(times[1]);
            }
          check_input(numbers && std::isfinite(s.start) &&
                        std::isfinite(s.end) && s.start < s.end,
                      where,
                      label + ": '" + parts[0] +
                        "' is not two finite times start < end",
                      allowed);
          check_input(segments.empty() || s.start >= segments.back().end,
                      where,
                      label + " starts before the previous segment ends",
                      allowed);
          s.velocity = parse_vector<dim>(parts[1], name + " (" + label + ")");
          if (parts.size() == 3)
            s.angular_velocity =
              parse_axial_vector<dim>(parts[2], name + " (" + label + ")");
          segments.push_back(s);
        }
      check_input(!segments.empty(), where, "no segment given", allowed);
      return segments;
    }
  } // namespace



  template <int dim>
  std::unique_ptr<Wall<dim>>
  WallData::create(const std::string &section,
                   const unsigned int n_materials) const
  {
    const auto where = [&](const std::string &name) {
      return "parameter '" + section + "/" + name + "'";
    };
    check_input(material < n_materials,
                where("material"),
                "material " + std::to_string(material) + " is not defined",
                "an index below 'Materials/number of materials' = " +
                  std::to_string(n_materials));
    WallMotion<dim> motion;
    motion.rotation_center = Point<dim>(
      parse_vector<dim>(rotation_center, section + "/rotation center"));
    if (!motion_segments.empty())
      {
        const WallData defaults;
        check_input(velocity == defaults.velocity &&
                      angular_velocity == defaults.angular_velocity &&
                      motion_start == defaults.motion_start &&
                      motion_end == defaults.motion_end,
                    where("motion segments"),
                    "both 'motion segments' and velocity, angular velocity "
                    "or motion start/end are set",
                    "either the segments or the single motion");
        motion.segments =
          parse_motion_segments<dim>(motion_segments,
                                     section + "/motion segments");
      }
    else
      {
        check_input(motion_end >= motion_start,
                    where("motion end"),
                    "motion end " + MeltDEM::to_string(motion_end) +
                      " is before motion start " +
                      MeltDEM::to_string(motion_start),
                    "motion end >= motion start");
        motion.segments.push_back(
          {motion_start,
           motion_end,
           parse_vector<dim>(velocity, section + "/velocity"),
           parse_axial_vector<dim>(angular_velocity,
                                   section + "/angular velocity")});
      }
    const WallSide wall_side =
      side == "inside" ? WallSide::inside : WallSide::outside;

    if (type == "plane")
      {
        const Tensor<1, dim> n = parse_vector<dim>(normal, section + "/normal");
        check_input(n.norm() > 0,
                    where("normal"),
                    "the normal is zero",
                    "a nonzero vector");
        return std::make_unique<PlaneWall<dim>>(
          Point<dim>(parse_vector<dim>(point, section + "/point")),
          n,
          material,
          motion);
      }
    if (type == "box")
      {
        const Point<dim> a(parse_vector<dim>(lower, section + "/lower corner"));
        const Point<dim> b(parse_vector<dim>(upper, section + "/upper corner"));
        for (int d = 0; d < dim; ++d)
          check_input(
            a[d] < b[d],
            where("upper corner"),
            "upper corner is not above the lower corner in direction " +
              std::to_string(d),
            "lower[d] < upper[d] for every d");
        return std::make_unique<BoxWall<dim>>(a,
                                              b,
                                              wall_side,
                                              material,
                                              motion);
      }
    if (type == "cylinder" || type == "sphere")
      {
        check_input(radius > 0 && std::isfinite(radius),
                    where("radius"),
                    "radius " + MeltDEM::to_string(radius),
                    "a finite value > 0");
        if (type == "sphere")
          return std::make_unique<SphereWall<dim>>(
            Point<dim>(parse_vector<dim>(center, section + "/center")),
            radius,
            wall_side,
            material,
            motion);
        // in 2D the axis is the plane's normal whatever the parameter says
        const Tensor<1, dim> a = dim == 2 ?
                                   Tensor<1, dim>(Point<dim>::unit_vector(0)) :
                                   parse_vector<dim>(axis, section + "/axis");
        check_input(a.norm() > 0,
                    where("axis"),
                    "the axis is zero",
                    "a nonzero vector");
        return std::make_unique<CylinderWall<dim>>(
          Point<dim>(parse_vector<dim>(point, section + "/point")),
          a,
          radius,
          wall_side,
          material,
          motion);
      }
    check_input(step > 0,
                where("finite difference step"),
                "step " + MeltDEM::to_string(step),
                "> 0");
    try
      {
        auto           wall = std::make_unique<ExpressionWall<dim>>(expression,
                                                          step,
                                                          material,
                                                          motion);
        Tensor<1, dim> n;
        wall->distance(Point<dim>(), n);
        return wall;
      }
    catch (const ExceptionBase &e)
      {
        std::ostringstream info;
        e.print_info(info);
        throw InputError(
          input_error_message(where("expression"),
                              "'" + expression +
                                "' cannot be parsed: " + info.str(),
                              dim == 3 ? "a muParser expression in x, y, z, t" :
                                         "a muParser expression in x, y, t"));
      }
  }



  template class Wall<2>;
  template class Wall<3>;
  template class PlaneWall<2>;
  template class PlaneWall<3>;
  template class BoxWall<2>;
  template class BoxWall<3>;
  template class CylinderWall<2>;
  template class CylinderWall<3>;
  template class SphereWall<2>;
  template class SphereWall<3>;
  template class ExpressionWall<2>;
  template class ExpressionWall<3>;
  template std::unique_ptr<Wall<2>>
  WallData::create<2>(const std::string &, const unsigned int) const;
  template std::unique_ptr<Wall<3>>
  WallData::create<3>(const std::string &, const unsigned int) const;
} // namespace MeltDEM::DEM

#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/flow/flow_geometry.h>
#include <meltdem/flow/obstacles.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace MeltDEM::Flow
{
  namespace
  {
    /// A boundary velocity (u_x(y), 0, 0): the inflow profiles.
    template <int dim>
    class XVelocity : public Function<dim>
    {
    public:
      explicit XVelocity(const std::function<double(double)> &u_x)
        : Function<dim>(dim)
        , u_x(u_x)
      {
      }
      double
      value(const Point<dim> &x, const unsigned int c) const override
      {
        return c == 0 ? u_x(x[1]) : 0.;
      }

    private:
      const std::function<double(double)> u_x;
    };

    /// 'a; b; c' -> parsed vectors (empty entries not allowed).
    template <int dim, typename T, typename Parse>
    std::vector<T>
    parse_list_of(const std::string &text,
                  const std::string &parameter,
                  const Parse       &parse)
    {
      std::vector<T> values;
      for (const auto &item : split_list(text, ';'))
        values.push_back(parse(item, parameter));
      return values;
    }
  } // namespace



  template <int dim>
  FlowGeometry<dim>::FlowGeometry(const FlowSceneData &data)
    : data(data)
  {
    const std::string S = "Flow scene/";
    data.flow.check("Flow");
    channel =
      data.geometry == "channel with cylinder" || data.geometry == "channel";
    check_input(!channel || dim == 2,
                "parameter '" + S + "Geometry/geometry'",
                data.geometry + " in " + std::to_string(dim) + "D",
                "box in 3D (the channels are 2D)");
    check_input(channel ?
                  (data.inflow == "parabolic" || data.inflow == "none") :
                  data.inflow != "parabolic",
                "parameter '" + S + "Geometry/inflow'",
                data.inflow + " for geometry " + data.geometry,
                channel ? "parabolic or none" : "uniform, shear or none");
    check_input(data.inflow != "jet" || data.jet_width > 0,
                "parameter '" + S + "Geometry/jet width'",
                to_string(data.jet_width),
                "a width > 0");
    check_input(std::isfinite(data.velocity) && std::isfinite(data.shear_rate),
                "parameter '" + S + "Geometry/velocity'",
                "not finite",
                "a finite number");
    check_input(data.end_time > 0 && std::isfinite(data.end_time),
                "parameter '" + S + "Time/end time'",
                to_string(data.end_time),
                "a finite time > 0");
    check_input(data.time_step >= 0 && std::isfinite(data.time_step),
                "parameter '" + S + "Time/time step'",
                to_string(data.time_step),
                "0 (automatic) or a finite step > 0");
    check_input(data.courant_number > 0 && std::isfinite(data.courant_number),
                "parameter '" + S + "Time/Courant number'",
                to_string(data.courant_number),
                "a finite number > 0");

    cells.assign(dim, 1);
    if (channel)
      upper = dim == 2 ? Point<dim>(2.2, 0.41) : Point<dim>();
    else if (data.geometry == "ball")
      {
        check_input(data.ball_radius > 0 && std::isfinite(data.ball_radius),
                    "parameter '" + S + "Geometry/ball radius'",
                    to_string(data.ball_radius),
                    "a finite radius > 0");
        check_input(data.inflow == "uniform" || data.inflow == "none",
                    "parameter '" + S + "Geometry/inflow'",
                    data.inflow + " for the ball",
                    "uniform or none");
        for (int d = 0; d < dim; ++d)
          {
            lower[d] = -data.ball_radius;
            upper[d] = data.ball_radius;
          }
      }
    else
      {
        lower = Point<dim>(
          parse_vector<dim>(data.lower, S + "Geometry/lower corner"));
        upper = Point<dim>(
          parse_vector<dim>(data.upper, S + "Geometry/upper corner"));
        cells = parse_subdivisions<dim>(data.subdivisions,
                                        S + "Geometry/subdivisions");
        for (int d = 0; d < dim; ++d)
          check_input(upper[d] > lower[d],
                      "parameter '" + S + "Geometry/upper corner'",
                      "not above the lower corner in direction " +
                        std::to_string(d),
                      "upper > lower in every direction");
      }

    // obstacles
    const auto centres =
      parse_list_of<dim, Tensor<1, dim>>(data.centres,
                                         S + "Obstacles/centres",
                                         parse_vector<dim>);
    std::vector<double> radii;
    for (const auto &r : split_list(data.radii))
      {
        char        *end   = nullptr;
        const double value = std::strtod(r.c_str(), &end);
        check_input(end != r.c_str() && *end == '\0' && value > 0 &&
                      std::isfinite(value),
                    "parameter '" + S + "Obstacles/radii'",
                    "'" + r + "'",
                    "finite radii > 0");
        radii.push_back(value);
      }
    check_input(radii.size() == centres.size(),
                "parameter '" + S + "Obstacles/radii'",
                std::to_string(radii.size()) + " radii for " +
                  std::to_string(centres.size()) + " centres",
                "one radius per centre");
    const auto velocities =
      parse_list_of<dim, Tensor<1, dim>>(data.velocities,
                                         S + "Obstacles/velocities",
                                         parse_vector<dim>);
    const auto spins =
      parse_list_of<dim, AngularVector<dim>>(data.angular_velocities,
                                             S + "Obstacles/angular velocities",
                                             parse_axial_vector<dim>);
    check_input(velocities.empty() || velocities.size() == centres.size(),
                "parameter '" + S + "Obstacles/velocities'",
                std::to_string(velocities.size()) + " entries",
                "none or one per centre");
    check_input(spins.empty() || spins.size() == centres.size(),
                "parameter '" + S + "Obstacles/angular velocities'",
                std::to_string(spins.size()) + " entries",
                "none or one per centre");
    obstacles.resize(centres.size());
    for (unsigned int i = 0; i < centres.size(); ++i)
      {
        obstacles[i].id     = i;
        obstacles[i].centre = Point<dim>(centres[i]);
        obstacles[i].radius = radii[i];
        if (!velocities.empty())
          obstacles[i].velocity = velocities[i];
        if (!spins.empty())
          obstacles[i].angular_velocity = spins[i];
        if (data.geometry == "ball")
          check_input(centres[i].norm() < data.ball_radius,
                      "parameter '" + S + "Obstacles/centres'",
                      "obstacle " + std::to_string(i) +
                        " has its centre outside the domain",
                      "centres inside the ball");
        for (int d = 0; d < dim; ++d)
          check_input(centres[i][d] > lower[d] && centres[i][d] < upper[d],
                      "parameter '" + S + "Obstacles/centres'",
                      "obstacle " + std::to_string(i) +
                        " has its centre outside the domain",
                      "centres inside the mesh's bounding box");
      }
    // boundary conditions replacing the geometry's
    std::set<types::boundary_id> geometry_ids;
    if (data.geometry == "ball")
      geometry_ids = {0};
    else
      for (unsigned int i = 0; i < 2 * dim; ++i)
        geometry_ids.insert(i);
    std::string known_ids;
    for (const auto id : geometry_ids)
      known_ids += (known_ids.empty() ? "" : ", ") + std::to_string(id);
    for (const auto &text : split_list(data.free_slip))
      {
        char      *end = nullptr;
        const long id  = std::strtol(text.c_str(), &end, 10);
        check_input(end != text.c_str() && *end == '\0' && id >= 0 &&
                      geometry_ids.count(id) == 1,
                    "parameter '" + S + "Geometry/free slip boundaries'",
                    "'" + text + "'",
                    "boundary ids of the " + data.geometry + " (" + known_ids +
                      ")");
        check_input(data.geometry != "ball" &&
                      !(data.geometry == "channel with cylinder" && id == 2),
                    "parameter '" + S + "Geometry/free slip boundaries'",
                    "'" + text + "' is a curved boundary",
                    "plane boundaries");
        free_slip.insert(id);
      }
    for (const auto &text : split_list(data.periodic))
      {
        const std::string axes = dim == 2 ? "xy" : "xyz";
        check_input(data.geometry == "box" && text.size() == 1 &&
                      axes.find(text[0]) != std::string::npos,
                    "parameter '" + S + "Geometry/periodic directions'",
                    "'" + text + "' for the " + data.geometry,
                    "box: some of " +
                      std::string(dim == 2 ? "x, y" : "x, y, z"));
        const unsigned int d = axes.find(text[0]);
        periodic_directions.push_back(d);
        for (const unsigned int id : {2 * d, 2 * d + 1})
          {
            check_input(free_slip.count(id) == 0 && periodic_ids.count(id) == 0,
                        "parameter '" + S + "Geometry/periodic directions'",
                        "boundary " + std::to_string(id) +
                          " is also free slip or named twice",
                        "one condition per boundary");
            periodic_ids.insert(id);
          }
      }
    gravity = parse_vector<dim>(data.gravity, S + "Geometry/gravity");
    // a static drop: a 2D scene ignores the third coordinate of the default
    check_input(data.drop_radius >= 0 && std::isfinite(data.drop_radius),
                "parameter '" + S + "Interface/drop radius'",
                to_string(data.drop_radius),
                "0 (no drop) or a radius > 0");
    if (data.drop_radius > 0)
      {
        drop_centre =
          parse_point<dim>(data.drop_centre, S + "Interface/drop centre");
        check_input(data.surface_tension >= 0 &&
                      std::isfinite(data.surface_tension),
                    "parameter '" + S + "Interface/surface tension'",
                    to_string(data.surface_tension),
                    "a finite sigma >= 0");
      }

    for (const auto &p :
         parse_list_of<dim, Tensor<1, dim>>(data.pressure_points,
                                            S + "Geometry/pressure points",
                                            parse_vector<dim>))
      pressure_points.emplace_back(p);
    check_input(pressure_points.empty() || pressure_points.size() == 2,
                "parameter '" + S + "Geometry/pressure points'",
                std::to_string(pressure_points.size()) + " points",
                "none or two");

    // which faces get which condition
    if (data.geometry == "channel with cylinder")
      {
        inflow_ids  = {0};
        walls       = {2, 3};
        cylinder_id = 2;
      }
    else if (data.geometry == "channel")
      {
        inflow_ids = {0};
        walls      = {2, 3};
      }
    else if (data.geometry == "box")
      {
        for (unsigned int f = 0; f < 2 * dim; ++f)
          if (data.inflow == "jet")
            {
              if (f == 0)
                inflow_ids.push_back(f);
              else if (f == 2 || f >= 4)
                walls.push_back(f);
            }
          else if (data.inflow == "none")
            walls.push_back(f);
          else if (data.inflow == "shear" || f != 1)
            inflow_ids.push_back(f);
      }
    else if (data.geometry == "ball")
      (data.inflow == "none" ? walls : inflow_ids).push_back(0);
    // the scene's own conditions replace the geometry's on those faces
    for (auto *list : {&walls, &inflow_ids})
      list->erase(std::remove_if(list->begin(),
                                 list->end(),
                                 [&](const types::boundary_id id) {
                                   return free_slip.count(id) ||
                                          periodic_ids.count(id);
                                 }),
                  list->end());
  }



  template <int dim>
  void
  FlowGeometry<dim>::create_coarse_mesh(
    parallel::distributed::Triangulation<dim> &mesh) const
  {
    if constexpr (dim == 2)
      if (data.geometry == "channel with cylinder")
        GridGenerator::channel_with_cylinder(mesh, 0.03, 2, 2.0, true);
    if (data.geometry == "channel")
      GridGenerator::subdivided_hyper_rectangle(mesh,
                                                {22u, 4u},
                                                Point<dim>(),
                                                upper,
                                                true);
    else if (data.geometry == "box")
      GridGenerator::subdivided_hyper_rectangle(mesh,
                                                cells,
                                                lower,
                                                upper,
                                                true);
    else if (data.geometry == "ball")
      GridGenerator::hyper_ball(mesh, Point<dim>(), data.ball_radius);
    if (!periodic_directions.empty())
      {
        std::vector<GridTools::PeriodicFacePair<
          typename parallel::distributed::Triangulation<dim>::cell_iterator>>
          pairs;
        for (const auto d : periodic_directions)
          GridTools::collect_periodic_faces(mesh, 2 * d, 2 * d + 1, d, pairs);
        mesh.add_periodicity(pairs);
      }
  }



  template <int dim>
  std::shared_ptr<Function<dim>>
  FlowGeometry<dim>::inflow() const
  {
    std::shared_ptr<Function<dim>> inflow;
    if (data.inflow == "parabolic")
      inflow = std::make_shared<XVelocity<dim>>(
        [U = data.velocity, H = 0.41](const double y) {
          return 4 * U * y * (H - y) / (H * H);
        });
    else if (data.inflow == "uniform")
      {
        std::vector<double> u(dim, 0.);
        u[0]   = data.velocity;
        inflow = std::make_shared<Functions::ConstantFunction<dim>>(u);
      }
    else if (data.inflow == "jet")
      inflow =
        std::make_shared<XVelocity<dim>>([U   = data.velocity,
                                          y_j = lower[1] + data.jet_height,
                                          w = data.jet_width](const double y) {
          return U * std::exp(-(y - y_j) * (y - y_j) / (w * w));
        });
    else if (data.inflow == "shear")
      inflow = std::make_shared<XVelocity<dim>>(
        [G = data.shear_rate, y_c = 0.5 * (lower[1] + upper[1])](
          const double y) { return G * (y - y_c); });
    else
      inflow = std::make_shared<Functions::ZeroFunction<dim>>(dim);
    return inflow;
  }



  template <int dim>
  bool
  FlowGeometry<dim>::flag_for_obstacles(
    parallel::distributed::Triangulation<dim> &mesh,
    const std::vector<RigidBodyState<dim>>    &obstacles,
    const unsigned int                         extra_levels,
    const double                               margin) const
  {
    // the obstacles and their periodic images, so that the band crosses
    // periodic faces; a cell's reach is at most the coarse cell's diameter
    double coarse = 0;
    for (int d = 0; d < dim; ++d)
      coarse += std::pow((upper[d] - lower[d]) / cells[d], 2);
    std::vector<unsigned int>        origin;
    std::vector<RigidBodyState<dim>> all = obstacles;
    const auto                       images =
      periodic_images(obstacles, std::max(std::sqrt(coarse), margin), origin);
    all.insert(all.end(), images.begin(), images.end());
    // the obstacles binned: a cell asks only those that reach the box of
    // its centre grown by max(its diameter, margin) (cost per cell
    // independent of their number), then the exact distance decides
    ObstacleSet<dim> near_set;
    near_set.reinit(all, 0.);
    std::vector<unsigned int> near;
    const auto                target = [&](const auto &cell) {
      const Point<dim> c    = cell->center();
      const double     size = std::max(cell->diameter(), margin);
      bool             close = false;
      Point<dim>       lo = c, hi = c;
      for (int d = 0; d < dim; ++d)
        {
          lo[d] -= size;
          hi[d] += size;
        }
      near_set.candidates(BoundingBox<dim>({lo, hi}), near);
      for (const unsigned int i : near)
        close |= std::abs(c.distance(all[i].centre) - all[i].radius) < size;
      return int(data.refinements + (close ? extra_levels : 0));
    };
    bool changes = false;
    for (const auto &cell : mesh.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          int level = target(cell);
          // the same target on both sides of a periodic face (the
          // multigrid needs equal levels there)
          for (const auto f : cell->face_indices())
            if (cell->at_boundary(f) && cell->has_periodic_neighbor(f) &&
                cell->periodic_neighbor(f)->is_active())
              level = std::max(level, target(cell->periodic_neighbor(f)));
          if (cell->level() < level)
            cell->set_refine_flag();
          else if (cell->level() > level)
            cell->set_coarsen_flag();
          changes |= cell->level() != level;
        }
    return Utilities::MPI::logical_or(changes, mesh.get_communicator());
  }



  template <int dim>
  bool
  FlowGeometry<dim>::flag_periodic_mismatch(
    parallel::distributed::Triangulation<dim> &mesh) const
  {
    bool flagged = false;
    if (!periodic_directions.empty())
      for (const auto &cell : mesh.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const auto f : cell->face_indices())
            if (cell->at_boundary(f) && cell->has_periodic_neighbor(f) &&
                cell->periodic_neighbor(f)->has_children())
              {
                cell->clear_coarsen_flag();
                cell->set_refine_flag();
                flagged = true;
              }
    return Utilities::MPI::logical_or(flagged, mesh.get_communicator());
  }



  template <int dim>
  std::vector<RigidBodyState<dim>>
  FlowGeometry<dim>::periodic_images(
    const std::vector<RigidBodyState<dim>> &bodies,
    const double                            reach,
    std::vector<unsigned int>              &origin) const
  {
    std::vector<RigidBodyState<dim>> images;
    origin.clear();
    if (periodic_directions.empty())
      return images;
    const unsigned int n_codes = std::pow(3, dim);
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        // per direction the shifts that bring the sphere across a face:
        // -1, 0 or +1 periods
        std::array<std::array<bool, 3>, 3> shift{};
        for (int d = 0; d < dim; ++d)
          shift[d][1] = true;
        const double r = bodies[b].radius + reach;
        for (const auto d : periodic_directions)
          {
            const double x = bodies[b].centre[d];
            shift[d][2]    = x - r < lower[d]; // its image above the top
            shift[d][0]    = x + r > upper[d]; // and below the bottom
          }
        // code = sum_d k_d 3^d with the shift k_d - 1 periods; the middle
        // code (all k_d = 1) is the body itself
        for (unsigned int code = 0; code < n_codes; ++code)
          {
            if (code == (n_codes - 1) / 2)
              continue;
            RigidBodyState<dim> image = bodies[b];
            bool                valid = true;
            unsigned int        rest  = code;
            for (int d = 0; d < dim; ++d, rest /= 3)
              {
                const unsigned int k = rest % 3;
                valid &= shift[d][k];
                image.centre[d] +=
                  (static_cast<double>(k) - 1.) * (upper[d] - lower[d]);
              }
            if (!valid)
              continue;
            image.id = bodies[b].id + (static_cast<BodyId>(code) << 56);
            images.push_back(image);
            origin.push_back(b);
          }
      }
    return images;
  }



  template <int dim>
  void
  fold_images(std::vector<PartialLoad<dim>>   &loads,
              const std::vector<unsigned int> &origin)
  {
    const std::size_t n = loads.size() - origin.size();
    for (std::size_t j = 0; j < origin.size(); ++j)
      {
        PartialLoad<dim> &body = loads[origin[j]];
        body += loads[n + j];
        body.radius = std::max(body.radius, loads[n + j].radius);
      }
    loads.resize(n);
  }



  template <int dim>
  double
  FlowGeometry<dim>::characteristic_speed() const
  {
    double U0 = std::abs(data.velocity);
    if (data.inflow == "shear")
      U0 = std::abs(data.shear_rate) * 0.5 * (upper[1] - lower[1]);
    for (const auto &o : obstacles)
      U0 =
        std::max(U0, o.velocity.norm() + o.angular_velocity.norm() * o.radius);
    return U0;
  }



  template class FlowGeometry<2>;
  template class FlowGeometry<3>;
  template void
  fold_images(std::vector<PartialLoad<2>> &, const std::vector<unsigned int> &);
  template void
  fold_images(std::vector<PartialLoad<3>> &, const std::vector<unsigned int> &);
} // namespace MeltDEM::Flow

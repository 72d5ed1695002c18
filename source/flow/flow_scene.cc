#include <meltdem/core/atomic_file.h>
#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/core/progress_reporter.h>
#include <meltdem/core/section_timer.h>
#include <meltdem/flow/flow_scene.h>
#include <meltdem/flow/navier_stokes_solver.h>
#include <meltdem/io/csv.h>
#include <meltdem/level_set/capillary_force.h>
#include <meltdem/level_set/shapes.h>

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/data_out.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <type_traits>

namespace MeltDEM::Flow
{
  void
  FlowSceneData::add_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Flow scene");
    {
      prm.enter_subsection("Geometry");
      prm.add_parameter(
        "geometry",
        geometry,
        "channel with cylinder (Schaefer-Turek, body-fitted; 2D), channel "
        "(the same without the hole; 2D), box, or ball (a spherical "
        "container; inflow uniform: its wall moves at (U, 0, 0)).",
        Patterns::Selection("channel with cylinder|channel|box|ball"));
      prm.add_parameter("ball radius",
                        ball_radius,
                        "Ball: radius [m] of the spherical container (centre "
                        "at the origin).");
      prm.add_parameter("refinements",
                        refinements,
                        "Global refinements of the coarse mesh.",
                        Patterns::Integer(0, 12));
      prm.add_parameter("lower corner", lower, "Box: lower corner [m].");
      prm.add_parameter("upper corner", upper, "Box: upper corner [m].");
      prm.add_parameter("subdivisions",
                        subdivisions,
                        "Box: coarse cells per direction.");
      prm.add_parameter(
        "inflow",
        inflow,
        "parabolic (channels: 4 U y (H - y)/H^2 at x = 0), uniform (box: u = "
        "(U, 0, 0) on every face but the do-nothing outflow x = upper), shear "
        "(box: u = (G (y - y_centre), 0, 0) on every face), jet (box: "
        "u = (U exp(-((y - y_lower - y_j)/w)^2), 0, 0) at x = lower, no slip "
        "on the substrate y = lower (and the z faces), do-nothing on x = "
        "upper and y = upper) or none.",
        Patterns::Selection("parabolic|uniform|shear|jet|none"));
      prm.add_parameter("jet height",
                        jet_height,
                        "Jet: height y_j [m] of the jet axis above the lower "
                        "face.");
      prm.add_parameter("jet width",
                        jet_width,
                        "Jet: half width w [m] of the profile "
                        "U exp(-((y - y_j)/w)^2).");
      prm.add_parameter("velocity",
                        velocity,
                        "U [m/s] of the inflow (maximum of the parabola).");
      prm.add_parameter("shear rate", shear_rate, "G [1/s] of the shear.");
      prm.add_parameter(
        "free slip boundaries",
        free_slip,
        "Boundary ids 'i, j, ...' that get free slip (u . n = 0, no "
        "tangential traction) instead of the geometry's condition; plane "
        "boundaries only (channels and box).");
      prm.add_parameter(
        "periodic directions",
        periodic,
        "Box: directions 'x, y, z' (any of them) whose two faces are "
        "periodic, replacing their conditions.");
      prm.add_parameter("gravity",
                        gravity,
                        "Gravitational acceleration g [m/s^2] (body force "
                        "rho g).");
      prm.add_parameter("pressure points",
                        pressure_points,
                        "Two points 'x, y(, z); x, y(, z)' whose pressure "
                        "difference p(a) - p(b) goes to forces.csv.");
      prm.add_parameter("reference length",
                        reference_length,
                        "L [m] of the force coefficients c = 2F/(rho U^2 L) "
                        "(per unit depth in 2D; 0: none).");
      prm.add_parameter("reference velocity",
                        reference_velocity,
                        "U [m/s] of the force coefficients.");
      prm.leave_subsection();

      prm.enter_subsection("Interface");
      prm.add_parameter("drop radius",
                        drop_radius,
                        "Radius [m] of a static drop (a conservative level "
                        "set on the same mesh, not advected) whose surface "
                        "tension acts as the continuum surface force "
                        "sigma kappa grad phi; 0: none.");
      prm.add_parameter("drop centre", drop_centre, "Centre of the drop [m].");
      prm.add_parameter("surface tension",
                        surface_tension,
                        "sigma [N/m] of the drop's interface.");
      prm.add_parameter("interface width",
                        interface_width,
                        "Interface thickness eps in node spacings h_min/2 "
                        "(>= 1).");
      prm.leave_subsection();

      prm.enter_subsection("Obstacles");
      prm.add_parameter("centres",
                        centres,
                        "Centres of fixed or moving spheres (disks in 2D), "
                        "'x, y, z; x, y, z; ...' [m].");
      prm.add_parameter("radii", radii, "Radii, 'r0, r1, ...' [m].");
      prm.add_parameter("velocities",
                        velocities,
                        "Velocities 'vx, vy, vz; ...' [m/s] (empty: at rest).");
      prm.add_parameter(
        "refinements",
        obstacle_refinements,
        "Extra refinements of the cells within one cell "
        "size (diameter) of an obstacle's surface (at its initial "
        "position; see 'refinement interval').",
        Patterns::Integer(0, 8));
      prm.add_parameter(
        "refinement interval",
        refinement_interval,
        "Moving obstacles: adapt the mesh to their current positions every "
        "this many steps (refine ahead, coarsen behind, flow state "
        "interpolated); 0: the initial refinement stays.");
      prm.add_parameter("angular velocities",
                        angular_velocities,
                        "Angular velocities '...; ...' [1/s] (empty: none).");
      prm.add_parameter("move",
                        move_obstacles,
                        "Transient: the centres move with the velocities "
                        "(prescribed motion); false: fixed centres whose "
                        "surfaces move.");
      prm.leave_subsection();

      prm.enter_subsection("Time");
      prm.add_parameter(
        "mode",
        mode,
        "transient (BDF2 Navier-Stokes to the end time), steady "
        "navier-stokes (damped Newton iteration, see Flow/newton "
        "relaxation) or steady stokes.",
        Patterns::Selection("transient|steady navier-stokes|steady stokes"));
      prm.add_parameter("end time", end_time, "[s]");
      prm.add_parameter("time step",
                        time_step,
                        "[s]; 0: from the Courant number.");
      prm.add_parameter("Courant number",
                        courant_number,
                        "C = dt k max|u| / h of the automatic time step.");
      prm.add_parameter("Newton steps",
                        newton_steps,
                        "Steady Navier-Stokes: at most this many steps.");
      prm.add_parameter("steady tolerance",
                        steady_tolerance,
                        "Steady Navier-Stokes: converged when the nonlinear "
                        "residual fell by this factor from the Stokes "
                        "state's.",
                        Patterns::Double(0, 1));
      prm.leave_subsection();

      prm.enter_subsection("Output");
      prm.add_parameter("directory", directory, "Directory of all output.");
      prm.add_parameter("vtu interval",
                        vtu_interval,
                        "VTU frames (velocity, pressure, obstacle mask) every "
                        "this many steps; 0: only the last state.");
      prm.add_parameter("progress interval",
                        progress_interval,
                        "Wall-clock seconds between progress lines.");
      prm.add_parameter("timer summary", timer_summary, "Print the timers.");
      prm.leave_subsection();
    }
    prm.leave_subsection();
    prm.enter_subsection("Flow");
    flow.add_parameters(prm);
    prm.leave_subsection();
  }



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

    /// Stop with a message once the state is no longer finite.
    void
    check_finite(const FlowStatistics &s, const double t)
    {
      if (!std::isfinite(s.kinetic_energy) || !std::isfinite(s.max_velocity))
        throw SimulationError(
          "at t = " + to_string(t) +
          " s the flow state became infinite or NaN. Reduce 'Flow "
          "scene/Time/time step' (or the Courant number), or raise 'Flow/"
          "penalty' if a stiff obstacle penalty stalls the linear solver.");
    }

    /// VTU/PVTU frames and the PVD series (rewritten atomically).
    template <int dim>
    class FlowFrames
    {
    public:
      explicit FlowFrames(const std::string &directory)
        : directory(directory)
      {
      }

      template <int degree>
      void
      write(const NavierStokesSolver<dim, degree> &solver, const double time)
      {
        const auto &dof_u = solver.velocity_dof_handler();
        const auto &mesh  = dof_u.get_triangulation();
        // obstacle mask at the cell centres
        Vector<float>             mask(mesh.n_active_cells());
        std::vector<unsigned int> near;
        const ObstacleSet<dim>   &obstacles = solver.obstacle_set();
        for (const auto &cell : mesh.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const Point<dim> c = cell->center();
              obstacles.candidates(BoundingBox<dim>({c, c}), near);
              Tensor<1, dim> us;
              mask[cell->active_cell_index()] =
                near.empty() ? 0. : std::min(1., obstacles.mask(c, near, us));
            }
        DataOut<dim>             out;
        std::vector<std::string> names(dim, "velocity");
        std::vector<DataComponentInterpretation::DataComponentInterpretation>
          kinds(dim, DataComponentInterpretation::component_is_part_of_vector);
        out.attach_dof_handler(dof_u);
        out.add_data_vector(solver.solution().block(0),
                            names,
                            DataOut<dim>::type_dof_data,
                            kinds);
        out.add_data_vector(solver.pressure_dof_handler(),
                            solver.solution().block(1),
                            "pressure");
        out.add_data_vector(mask,
                            "obstacle_mask",
                            DataOut<dim>::type_cell_data);
        out.build_patches(solver.mapping(), 2);
        const MPI_Comm    comm = dof_u.get_triangulation().get_communicator();
        const std::string record =
          out.write_vtu_with_pvtu_record(directory + "/",
                                         "flow",
                                         index,
                                         comm,
                                         4);
        ++index;
        series.emplace_back(time, record);
        if (Utilities::MPI::this_mpi_process(comm) == 0)
          write_file_atomically(directory + "/flow.pvd", [&](std::ostream &o) {
            DataOutBase::write_pvd_record(o, series);
          });
      }

    private:
      const std::string                           directory;
      unsigned int                                index = 0;
      std::vector<std::pair<double, std::string>> series;
    };
  } // namespace



  template <int dim>
  void
  run_flow_scene(const FlowSceneData         &data,
                 std::ostream                &log,
                 const MPI_Comm               comm,
                 const std::function<void()> &before_output)
  {
    // ------------------------------------------------ checks, before output
    const std::string S = "Flow scene/";
    data.flow.check("Flow");
    const bool channel =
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

    Point<dim>                lower, upper;
    std::vector<unsigned int> cells(dim, 1);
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
    std::vector<RigidBodyState<dim>> obstacles(centres.size());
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
    std::set<types::boundary_id> free_slip, periodic_ids;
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
    std::vector<unsigned int> periodic_directions;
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
    const Tensor<1, dim> gravity =
      parse_vector<dim>(data.gravity, S + "Geometry/gravity");
    // a static drop: a 2D scene ignores the third coordinate of the default
    Point<dim> drop_centre;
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

    std::vector<Point<dim>> pressure_points;
    for (const auto &p :
         parse_list_of<dim, Tensor<1, dim>>(data.pressure_points,
                                            S + "Geometry/pressure points",
                                            parse_vector<dim>))
      pressure_points.emplace_back(p);
    check_input(pressure_points.empty() || pressure_points.size() == 2,
                "parameter '" + S + "Geometry/pressure points'",
                std::to_string(pressure_points.size()) + " points",
                "none or two");

    // ------------------------------------------------ mesh and solver
    parallel::distributed::Triangulation<dim> mesh(
      comm,
      Triangulation<dim>::limit_level_difference_at_vertices,
      parallel::distributed::Triangulation<dim>::construct_multigrid_hierarchy);
    std::vector<types::boundary_id> walls, inflow_ids;
    types::boundary_id              cylinder_id = numbers::invalid_boundary_id;
    if constexpr (dim == 2)
      if (data.geometry == "channel with cylinder")
        {
          GridGenerator::channel_with_cylinder(mesh, 0.03, 2, 2.0, true);
          inflow_ids  = {0};
          walls       = {2, 3};
          cylinder_id = 2;
        }
    if (data.geometry == "channel")
      {
        GridGenerator::subdivided_hyper_rectangle(mesh,
                                                  {22u, 4u},
                                                  Point<dim>(),
                                                  upper,
                                                  true);
        inflow_ids = {0};
        walls      = {2, 3};
      }
    else if (data.geometry == "box")
      {
        GridGenerator::subdivided_hyper_rectangle(mesh,
                                                  cells,
                                                  lower,
                                                  upper,
                                                  true);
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
      {
        GridGenerator::hyper_ball(mesh, Point<dim>(), data.ball_radius);
        (data.inflow == "none" ? walls : inflow_ids).push_back(0);
      }
    // the scene's own conditions replace the geometry's on those faces
    for (auto *list : {&walls, &inflow_ids})
      list->erase(std::remove_if(list->begin(),
                                 list->end(),
                                 [&](const types::boundary_id id) {
                                   return free_slip.count(id) ||
                                          periodic_ids.count(id);
                                 }),
                  list->end());
    if (!periodic_directions.empty())
      {
        std::vector<GridTools::PeriodicFacePair<
          typename parallel::distributed::Triangulation<dim>::cell_iterator>>
          pairs;
        for (const auto d : periodic_directions)
          GridTools::collect_periodic_faces(mesh, 2 * d, 2 * d + 1, d, pairs);
        mesh.add_periodicity(pairs);
      }
    mesh.refine_global(data.refinements);
    // refinement around the obstacles: the target level of a cell is the
    // global one plus the extra levels within one cell diameter of a
    // surface; flags move every cell one level towards its target
    const auto flag_for_obstacles = [&]() {
      bool changes = false;
      for (const auto &cell : mesh.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            bool near = false;
            for (const auto &o : obstacles)
              near |= std::abs(cell->center().distance(o.centre) - o.radius) <
                      cell->diameter();
            const unsigned int target =
              data.refinements + (near ? data.obstacle_refinements : 0);
            if (cell->level() < int(target))
              cell->set_refine_flag();
            else if (cell->level() > int(target))
              cell->set_coarsen_flag();
            changes |= cell->level() != int(target);
          }
      return Utilities::MPI::logical_or(changes, comm);
    };
    for (unsigned int level = 0; level < data.obstacle_refinements; ++level)
      if (flag_for_obstacles())
        mesh.execute_coarsening_and_refinement();

    // the rest for the velocity degree of the prm file (checked above)
    const auto solve_scene = [&](const auto degree_constant) {
      constexpr int                   degree = decltype(degree_constant)::value;
      NavierStokesSolver<dim, degree> solver(mesh, data.flow);
      std::shared_ptr<Function<dim>>  inflow;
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
        inflow = std::make_shared<XVelocity<dim>>(
          [U   = data.velocity,
           y_j = lower[1] + data.jet_height,
           w   = data.jet_width](const double y) {
            return U * std::exp(-(y - y_j) * (y - y_j) / (w * w));
          });
      else if (data.inflow == "shear")
        inflow = std::make_shared<XVelocity<dim>>(
          [G = data.shear_rate, y_c = 0.5 * (lower[1] + upper[1])](
            const double y) { return G * (y - y_c); });
      else
        inflow = std::make_shared<Functions::ZeroFunction<dim>>(dim);
      for (const auto id : inflow_ids)
        solver.set_dirichlet(id, inflow);
      for (const auto id : walls)
        solver.set_dirichlet(id,
                             std::make_shared<Functions::ZeroFunction<dim>>(
                               dim));
      for (const auto id : free_slip)
        solver.set_free_slip(id);
      for (const auto d : periodic_directions)
        solver.set_periodic(2 * d, 2 * d + 1, d);
      // a static drop: its level set on the same mesh, the capillary force
      std::unique_ptr<LevelSet::LevelSetSolver<dim, 2>> drop;
      std::shared_ptr<Function<dim>>                    capillary;
      if (data.drop_radius > 0)
        {
          LevelSet::LevelSetData interface;
          interface.interface_width = data.interface_width;
          interface.check(S + "Interface");
          drop =
            std::make_unique<LevelSet::LevelSetSolver<dim, 2>>(mesh, interface);
          drop->setup();
          drop->set_signed_distance(
            LevelSet::BallDistance<dim>(drop_centre, data.drop_radius));
          check_input(drop->epsilon() < 0.5 * data.drop_radius,
                      "parameter '" + S + "Interface/drop radius'",
                      to_string(data.drop_radius) +
                        " m, less than two interface widths (eps = " +
                        to_string(drop->epsilon()) + " m)",
                      "a drop resolved by the mesh (refine)");
          drop->compute_normal_and_curvature();
          capillary = std::make_shared<LevelSet::CapillaryForce<dim, 2>>(
            *drop,
            data.surface_tension);
        }
      if (gravity.norm() > 0 || capillary)
        {
          std::vector<double> g(dim);
          for (int d = 0; d < dim; ++d)
            g[d] = data.flow.density * gravity[d];
          // rho g plus the capillary force, one point lookup per point
          class Forces : public Function<dim>
          {
          public:
            Forces(const std::vector<double>            &g,
                   const std::shared_ptr<Function<dim>> &capillary)
              : Function<dim>(dim)
              , g(g)
              , capillary(capillary)
            {
            }
            void
            vector_value(const Point<dim> &x, Vector<double> &f) const override
            {
              if (capillary)
                capillary->vector_value(x, f);
              else
                f = 0;
              for (int d = 0; d < dim; ++d)
                f[d] += g[d];
            }
            double
            value(const Point<dim> &x, const unsigned int c) const override
            {
              Vector<double> f(dim);
              vector_value(x, f);
              return f[c];
            }

          private:
            const std::vector<double>            g;
            const std::shared_ptr<Function<dim>> capillary;
          };
          solver.set_body_force(std::make_shared<Forces>(g, capillary));
        }
      solver.setup();
      solver.set_obstacles(obstacles);

      // ------------------------------------------------ output
      const bool root = Utilities::MPI::this_mpi_process(comm) == 0;
      if (before_output)
        before_output();
      if (root)
        create_directories(data.directory);
      log << "Flow scene: " << data.geometry << " (" << dim << "D), "
          << mesh.n_global_active_cells() << " cells, "
          << solver.velocity_dof_handler().n_dofs() << " + "
          << solver.pressure_dof_handler().n_dofs()
          << " velocity + pressure DoFs (Q2/Q1), smallest cell "
          << solver.cell_size() << " m, " << obstacles.size()
          << " obstacles, mode " << data.mode << "\n"
          << "  rho " << data.flow.density << " kg/m^3, mu "
          << data.flow.viscosity << " Pa s, penalty eta " << data.flow.penalty
          << " s\n";

      if (drop)
        log << "  static drop: radius " << data.drop_radius << " m, surface "
            << "tension " << data.surface_tension << " N/m, interface width "
            << drop->epsilon() << " m; Young-Laplace pressure jump "
            << data.surface_tension * (dim - 1) / data.drop_radius << " Pa\n";
      for (unsigned int i = 0; i < obstacles.size(); ++i)
        if (obstacles[i].radius < 2 * data.flow.mask_width * solver.cell_size())
          log << "  note: obstacle " << i << " (radius " << obstacles[i].radius
              << " m) is less than two mask widths ("
              << 2 * data.flow.mask_width * solver.cell_size()
              << " m): its smoothed indicator stays below 1 over much of it, "
                 "so it acts smaller and more permeable; raise 'Flow scene/"
                 "Obstacles/refinements' to resolve it\n";

      std::vector<std::string> force_columns = {"time"};
      const auto add_body_columns = [&](const std::string &name, bool torque) {
        const char *axes[] = {"x", "y", "z"};
        for (int d = 0; d < dim; ++d)
          force_columns.push_back(name + "_F" + axes[d]);
        if (torque)
          for (int d = 0; d < axial_dim<dim>; ++d)
            force_columns.push_back(name + "_T" + axes[dim == 2 ? 2 : d]);
        if (data.reference_length > 0 && data.reference_velocity > 0)
          {
            force_columns.push_back(name + "_c_D");
            force_columns.push_back(name + "_c_L");
          }
      };
      if (cylinder_id != numbers::invalid_boundary_id)
        add_body_columns("cylinder", false);
      for (unsigned int i = 0; i < obstacles.size(); ++i)
        add_body_columns("obstacle" + std::to_string(i), true);
      if (!pressure_points.empty())
        force_columns.push_back("pressure_difference");
      IO::CSVWriter forces, statistics;
      if (root)
        {
          forces.open(data.directory + "/forces.csv", force_columns);
          statistics.open(data.directory + "/statistics.csv",
                          {"time",
                           "step",
                           "time_step",
                           "courant_number",
                           "kinetic_energy",
                           "divergence_l2",
                           "linear_iterations"});
        }
      const double coefficient_scale =
        data.reference_length > 0 && data.reference_velocity > 0 ?
          2. / (data.flow.density * data.reference_velocity *
                data.reference_velocity * data.reference_length) :
          0.;
      const auto write_forces = [&](const double time) {
        std::vector<double> row = {time};
        const auto          add = [&](const Tensor<1, dim> &F) {
          for (int d = 0; d < dim; ++d)
            row.push_back(F[d]);
        };
        const auto add_coefficients = [&](const Tensor<1, dim> &F) {
          if (coefficient_scale > 0)
            {
              row.push_back(coefficient_scale * F[0]);
              row.push_back(coefficient_scale * F[1]);
            }
        };
        if (cylinder_id != numbers::invalid_boundary_id)
          {
            const Tensor<1, dim> F = solver.boundary_force(cylinder_id);
            add(F);
            add_coefficients(F);
          }
        for (const auto &load : solver.obstacle_loads())
          {
            add(load.force);
            for (int d = 0; d < axial_dim<dim>; ++d)
              row.push_back(load.torque[d]);
            add_coefficients(load.force);
          }
        if (!pressure_points.empty())
          row.push_back(solver.pressure_at(pressure_points[0]) -
                        solver.pressure_at(pressure_points[1]));
        if (root)
          forces.add_row(row);
      };
      FlowFrames<dim> frames(data.directory);
      SectionTimer    timer;

      if (data.mode != "transient")
        {
          SolverInfo info;
          {
            SectionTimer::Scope scope(&timer, "solve");
            info = data.mode == "steady stokes" ?
                     solver.solve() :
                     solver.solve_navier_stokes(data.newton_steps,
                                                data.steady_tolerance);
          }
          const FlowStatistics s = solver.statistics();
          if (root)
            statistics.add_row({0,
                                0,
                                0,
                                0,
                                s.kinetic_energy,
                                s.divergence_l2,
                                double(info.iterations)});
          {
            SectionTimer::Scope scope(&timer, "loads");
            write_forces(0);
          }
          {
            SectionTimer::Scope scope(&timer, "output");
            frames.write(solver, 0);
          }
          log << "steady state: " << info.nonlinear_steps << " Newton steps, "
              << info.iterations << " FGMRES iterations, kinetic energy "
              << s.kinetic_energy << ", ||div u|| " << s.divergence_l2 << "\n";
        }
      else
        {
          // a characteristic speed for the first step (the fluid starts at
          // rest): the boundary velocity
          double U0 = std::abs(data.velocity);
          if (data.inflow == "shear")
            U0 = std::abs(data.shear_rate) * 0.5 * (upper[1] - lower[1]);
          for (const auto &o : obstacles)
            U0 = std::max(U0,
                          o.velocity.norm() +
                            o.angular_velocity.norm() * o.radius);
          const double h = solver.cell_size();
          if (data.time_step > 0 && U0 > 0)
            {
              const double C = data.time_step * 2 * U0 / h;
              log << "  time step " << data.time_step << " s: Courant number "
                  << C << " at the boundary speed " << U0 << " m/s";
              if (C > 1)
                log << " (above 1: the semi-implicit scheme stays stable, but "
                       "expect more iterations and a first-order-like "
                       "accuracy; lower 'Flow scene/Time/time step' for "
                       "accuracy)";
              log << "\n";
            }
          ProgressReporter progress(log,
                                    0,
                                    data.end_time,
                                    data.progress_interval);
          unsigned long    step = 0, mesh_changes = 0;
          double           t = 0;
          while (t < data.end_time * (1 - 1e-12))
            {
              double dt = data.time_step;
              if (dt == 0)
                {
                  dt = solver.courant_time_step(data.courant_number);
                  if (!std::isfinite(dt))
                    dt = U0 > 0 ? data.courant_number * h / (2 * U0) :
                                  data.end_time / 100;
                }
              dt = std::min(dt, data.end_time - t);
              SolverInfo info;
              {
                SectionTimer::Scope scope(&timer, "time step");
                info = solver.advance(dt);
              }
              t = solver.time();
              ++step;
              const FlowStatistics s = solver.statistics();
              check_finite(s, t);
              if (root)
                statistics.add_row({t,
                                    double(step),
                                    dt,
                                    dt * 2 * s.max_velocity / h,
                                    s.kinetic_energy,
                                    s.divergence_l2,
                                    double(info.iterations)});
              {
                SectionTimer::Scope scope(&timer, "loads");
                write_forces(t);
              }
              if (data.vtu_interval > 0 && step % data.vtu_interval == 0)
                {
                  SectionTimer::Scope scope(&timer, "output");
                  frames.write(solver, t);
                }
              progress.update(step, t);
              if (data.move_obstacles && !obstacles.empty())
                {
                  SectionTimer::Scope scope(&timer, "obstacles");
                  for (unsigned int i = 0; i < obstacles.size(); ++i)
                    {
                      obstacles[i].centre += dt * obstacles[i].velocity;
                      for (int d = 0; d < dim; ++d)
                        if (!(obstacles[i].centre[d] > lower[d] &&
                              obstacles[i].centre[d] < upper[d]))
                          throw SimulationError(
                            "at t = " + to_string(t) + " s obstacle " +
                            std::to_string(i) +
                            " left the domain (prescribed motion); shorten "
                            "'Flow scene/Time/end time' or change its velocity.");
                    }
                  solver.set_obstacles(obstacles);
                }
              if (data.move_obstacles && data.refinement_interval > 0 &&
                  data.obstacle_refinements > 0 &&
                  step % data.refinement_interval == 0)
                {
                  SectionTimer::Scope scope(&timer, "mesh adaptation");
                  // a cell moves one level per pass: as many passes as levels
                  for (unsigned int pass = 0;
                       pass < data.obstacle_refinements && flag_for_obstacles();
                       ++pass)
                    {
                      solver.prepare_mesh_change();
                      mesh.execute_coarsening_and_refinement();
                      solver.finish_mesh_change();
                      ++mesh_changes;
                    }
                }
            }
          if (data.vtu_interval == 0 || step % data.vtu_interval != 0)
            {
              SectionTimer::Scope scope(&timer, "output");
              frames.write(solver, t);
            }
          progress.finish(step, t);
          if (mesh_changes > 0)
            log << mesh_changes << " mesh changes following the obstacles, "
                << mesh.n_global_active_cells() << " cells at the end\n";
        }
      log << "wrote " << data.directory
          << "/statistics.csv, forces.csv, flow.pvd (VTU frames)\n";
      if (data.timer_summary)
        timer.print_summary(log, comm);
    };
    if (data.flow.velocity_degree == 3)
      solve_scene(std::integral_constant<int, 3>());
    else
      solve_scene(std::integral_constant<int, 2>());
  }

  template void
  run_flow_scene<2>(const FlowSceneData &,
                    std::ostream &,
                    const MPI_Comm,
                    const std::function<void()> &);
  template void
  run_flow_scene<3>(const FlowSceneData &,
                    std::ostream &,
                    const MPI_Comm,
                    const std::function<void()> &);
} // namespace MeltDEM::Flow

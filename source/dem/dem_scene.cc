#include <meltdem/core/atomic_file.h>
#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/core/progress_reporter.h>
#include <meltdem/core/section_timer.h>
#include <meltdem/dem/dem_output.h>
#include <meltdem/dem/dem_scene.h>
#include <meltdem/io/csv.h>
#include <meltdem/io/particle_vtu_writer.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace MeltDEM::DEM
{
  void
  DEMOutputData::add_parameters(ParameterHandler &prm)
  {
    prm.add_parameter("directory", directory, "Directory of all output files.");
    prm.add_parameter("base name",
                      base_name,
                      "Base name of the particle VTU/PVD files.");
    prm.add_parameter(
      "particle output interval",
      particle_interval,
      "Simulated time [s] between particle VTU frames; 0: none.");
    prm.add_parameter("statistics interval",
                      statistics_interval,
                      "Simulated time [s] between rows of statistics.csv "
                      "(energies, contacts, largest overlap, dt); 0: none.");
    prm.add_parameter("history particle ids",
                      history_ids,
                      "Comma separated ids of the particles whose state goes "
                      "to history.csv.",
                      Patterns::List(Patterns::Integer(0),
                                     0,
                                     Patterns::List::max_int_value,
                                     ","));
    prm.add_parameter(
      "history interval",
      history_interval,
      "Simulated time [s] between rows of history.csv; 0: none.");
    prm.add_parameter("progress interval",
                      progress_interval,
                      "Wall time [s] between progress lines; 0: none.");
    prm.add_parameter("timer summary",
                      timer_summary,
                      "Print a timer summary at the end.");
  }



  void
  DEMSceneData::add_parameters(ParameterHandler  &prm,
                               const unsigned int n_materials,
                               const unsigned int n_walls)
  {
    prm.enter_subsection("Time");
    time.add_parameters(prm);
    prm.leave_subsection();

    prm.enter_subsection("Domain");
    prm.add_parameter(
      "lower corner",
      domain_lower,
      "Lower corner of the domain [m]; particles leaving it are removed.",
      vector_pattern());
    prm.add_parameter("upper corner",
                      domain_upper,
                      "Upper corner of the domain [m].",
                      vector_pattern());
    prm.add_parameter(
      "disk thickness",
      disk_thickness,
      "2D only: thickness h [m] of the disks (mass pi R^2 h rho); "
      "0: each disk as thick as its diameter.");
    prm.add_parameter("periodic directions",
                      periodic_directions,
                      "Directions in which the domain is periodic: contacts "
                      "and their histories act across the opposite faces.",
                      Patterns::MultipleSelection("x|y|z"));
    prm.add_parameter("rebalance interval",
                      rebalance_interval,
                      "With several MPI ranks: move the boundaries between "
                      "the ranks' boxes to balance the particles at every "
                      "k-th rebuild of the neighbour lists; 0: only at the "
                      "start.");
    prm.leave_subsection();

    prm.enter_subsection("Body force");
    prm.add_parameter("gravity",
                      gravity,
                      "Gravitational acceleration [m/s^2].",
                      vector_pattern());
    prm.leave_subsection();

    materials.resize(n_materials);
    pairs.assign(n_materials, std::vector<MaterialPairData>(n_materials));
    prm.enter_subsection("Materials");
    prm.declare_entry("number of materials",
                      std::to_string(n_materials),
                      Patterns::Integer(1, 255),
                      "Number of subsections 'material 0', 'material 1', ... "
                      "(particles and walls refer to them by index).");
    for (unsigned int m = 0; m < n_materials; ++m)
      {
        prm.enter_subsection("material " + std::to_string(m));
        materials[m].add_parameters(prm);
        prm.leave_subsection();
      }
    prm.leave_subsection();

    prm.enter_subsection("Contact");
    contact.add_parameters(prm);
    for (unsigned int a = 0; a < n_materials; ++a)
      for (unsigned int b = a; b < n_materials; ++b)
        {
          prm.enter_subsection("pair " + std::to_string(a) + " " +
                               std::to_string(b));
          pairs[a][b].add_parameters(prm);
          prm.leave_subsection();
        }
    prm.leave_subsection();

    prm.enter_subsection("Contact detection");
    prm.add_parameter("skin",
                      skin,
                      "Verlet skin [m]; 0: a tenth of the largest diameter.");
    prm.add_parameter("overlap limit",
                      overlap_limit,
                      "Stop with an error if an overlap exceeds this fraction "
                      "of the smaller radius.");
    prm.add_parameter("sort interval",
                      sort_interval,
                      "Sort the particles in memory at every k-th rebuild of "
                      "the neighbour lists; 0: never.");
    prm.leave_subsection();

    walls.resize(n_walls);
    prm.enter_subsection("Walls");
    prm.declare_entry("number of walls",
                      std::to_string(n_walls),
                      Patterns::Integer(0, 1000),
                      "Number of subsections 'wall 0', 'wall 1', ...");
    for (unsigned int w = 0; w < n_walls; ++w)
      {
        prm.enter_subsection("wall " + std::to_string(w));
        walls[w].add_parameters(prm);
        prm.leave_subsection();
      }
    prm.leave_subsection();

    prm.enter_subsection("Insertion");
    insertion.add_parameters(prm);
    prm.leave_subsection();

    prm.enter_subsection("Output");
    output.add_parameters(prm);
    prm.leave_subsection();

    prm.enter_subsection("Checkpoint");
    checkpoint.add_parameters(prm);
    prm.leave_subsection();

    prm.enter_subsection("Layer analysis");
    layer.add_parameters(prm);
    prm.leave_subsection();
  }



  template <int dim>
  DEMScene<dim>::DEMScene(const DEMSceneData &scene_data,
                          std::ostream       &log,
                          const MPI_Comm      comm)
    : data(scene_data)
    , log(log)
    , comm(comm)
  {
    data.time.check("Time");
    for (unsigned int m = 0; m < data.materials.size(); ++m)
      data.materials[m].check("Materials/material " + std::to_string(m));
    for (unsigned int a = 0; a < data.materials.size(); ++a)
      for (unsigned int b = a; b < data.materials.size(); ++b)
        data.pairs[a][b].check("Contact/pair " + std::to_string(a) + " " +
                               std::to_string(b));
    data.contact.check("Contact");
    check_input(data.skin >= 0 && std::isfinite(data.skin),
                "parameter 'Contact detection/skin'",
                to_string(data.skin),
                "0 (automatic) or a finite length > 0 [m]");
    check_input(data.overlap_limit > 0 && data.overlap_limit <= 1,
                "parameter 'Contact detection/overlap limit'",
                to_string(data.overlap_limit),
                "0 < limit <= 1");
    check_input(data.disk_thickness >= 0,
                "parameter 'Domain/disk thickness'",
                to_string(data.disk_thickness),
                "0 (one diameter) or a thickness > 0 [m]");
    check_input(data.output.progress_interval >= 0 &&
                  data.output.particle_interval >= 0 &&
                  data.output.statistics_interval >= 0 &&
                  data.output.history_interval >= 0,
                "subsection 'Output'",
                "a negative interval",
                "intervals >= 0 (0: off)");

    // symmetric pair table
    std::vector<std::vector<MaterialPairData>> pairs = data.pairs;
    for (unsigned int a = 0; a < pairs.size(); ++a)
      for (unsigned int b = 0; b < a; ++b)
        pairs[a][b] = pairs[b][a];
    const ContactProperties properties(data.materials, pairs, data.contact);

    DEMSolverSettings<dim> settings;
    settings.gravity = parse_vector<dim>(data.gravity, "Body force/gravity");
    settings.skin    = data.skin;
    settings.overlap_limit = data.overlap_limit;
    settings.sort_interval = data.sort_interval;
    settings.use_domain    = true;
    settings.domain.lower =
      Point<dim>(parse_vector<dim>(data.domain_lower, "Domain/lower corner"));
    settings.domain.upper =
      Point<dim>(parse_vector<dim>(data.domain_upper, "Domain/upper corner"));
    for (int d = 0; d < dim; ++d)
      check_input(
        settings.domain.lower[d] < settings.domain.upper[d],
        "parameter 'Domain/upper corner'",
        "the upper corner is not above the lower corner in direction " +
          std::to_string(d),
        "lower[d] < upper[d] for every d");
    data.layer.check("Layer analysis",
                     dim == 3 ? settings.domain.length(1) : 0.);
    for (const auto &axis : split_list(data.periodic_directions))
      {
        const int d = axis == "x" ? 0 : (axis == "y" ? 1 : 2);
        check_input(d < dim,
                    "parameter 'Domain/periodic directions'",
                    "direction " + axis + " in a " + std::to_string(dim) +
                      "D scene",
                    dim == 3 ? "x, y, z" : "x, y");
        settings.domain.periodic[d] = true;
      }
    settings.rebalance_interval = data.rebalance_interval;
    dem                         = std::make_unique<DEMSolver<dim>>(properties,
                                           settings,
                                           data.disk_thickness,
                                           comm);

    for (unsigned int w = 0; w < data.walls.size(); ++w)
      dem->add_wall(data.walls[w].create<dim>("Walls/wall " + std::to_string(w),
                                              data.materials.size()));

    std::vector<ParticleSpec<dim>> specs;
    if (data.insertion.method == "csv")
      {
        check_input(!data.insertion.file.empty(),
                    "parameter 'Insertion/file'",
                    "no file given for method csv",
                    "the path of a CSV file");
        specs = read_particles_csv<dim>(data.insertion.file, properties);
      }
    else if (data.insertion.method == "lattice")
      specs = lattice_particles<dim>(data.insertion, properties);
    for (auto &wall : dem->walls())
      wall->set_time(data.time.start_time);
    if (data.insertion.method == "random")
      {
        // every rank draws the same waves (same seed, same inputs); rank 0
        // adds them
        inserter =
          std::make_unique<RandomInserter<dim>>(data.insertion, properties);
        std::string shortfall;
        specs = inserter->insert({}, dem->walls(), shortfall);
        check_input(shortfall.empty(),
                    "subsection 'Insertion' (random)",
                    shortfall);
      }
    next_id = specs.size();
    check_input(data.insertion.overlap_tolerance >= 0 &&
                  data.insertion.overlap_tolerance < 1,
                "parameter 'Insertion/overlap tolerance'",
                to_string(data.insertion.overlap_tolerance),
                "0 <= tolerance < 1");
    for (auto &wall : dem->walls())
      wall->set_time(data.time.start_time);
    check_insertion<dim>(specs,
                         dem->walls(),
                         settings.domain,
                         data.insertion.overlap_tolerance);
    // rank 0 holds the particles at first; initialize() distributes them
    dem->add_particles(Utilities::MPI::this_mpi_process(comm) == 0 ?
                         specs :
                         std::vector<ParticleSpec<dim>>(),
                       0);


    // Expected impact speed: two particles approaching each other at the
    // largest particle speed, or one meeting the fastest wall, plus a free
    // fall across the domain.
    double speed = data.time.expected_speed;
    if (speed == 0)
      {
        const auto &p              = dem->particles();
        double      particle_speed = 0, wall_speed = 0;
        for (unsigned int i = 0; i < p.n_owned(); ++i)
          particle_speed =
            std::max(particle_speed,
                     p.velocity[i].norm() +
                       p.angular_velocity[i].norm() * p.radius[i]);
        const double diagonal =
          (settings.domain.upper - settings.domain.lower).norm();
        for (const auto &wall : dem->walls())
          wall_speed =
            std::max(wall_speed,
                     wall->get_motion().velocity.norm() +
                       wall->get_motion().angular_velocity.norm() * diagonal);
        particle_speed = Utilities::MPI::max(particle_speed, comm);
        speed = std::max(2 * particle_speed, particle_speed + wall_speed);
        const double g = settings.gravity.norm();
        if (g > 0)
          {
            double height = 0;
            for (int d = 0; d < dim; ++d)
              height +=
                std::abs(settings.gravity[d]) / g * settings.domain.length(d);
            speed += std::sqrt(2. * g * height);
          }
      }
    dt_choice = choose_time_step<dim>(data.time,
                                      dem->particles(),
                                      properties,
                                      dem->walls(),
                                      speed,
                                      comm);

    for (const auto &entry : split_list(data.output.history_ids))
      history_ids.push_back(std::stoull(entry));
    for (const ParticleId id :
         (data.insertion.waves > 1 ? std::vector<ParticleId>() : history_ids))

      check_input(id < specs.size(),
                  "parameter 'Output/history particle ids'",
                  "there is no particle with id " + std::to_string(id),
                  "ids 0 .. " + std::to_string(specs.size()) +
                    " - 1 (insertion order)");
  }



  template <int dim>
  void
  DEMScene<dim>::run()
  {
    const ContactProperties &properties = dem->contact_properties();
    log << "MeltDEM DEM scene, " << dim << "D, "
        << Utilities::MPI::sum(dem->particles().n_owned(), comm)
        << " particles, " << dem->walls().size() << " walls\n";
    for (unsigned int m = 0; m < properties.size(); ++m)
      {
        const auto &mat = properties.material(m);
        log << "  material " << m << " '" << mat.name
            << "': E = " << mat.youngs_modulus
            << " Pa, nu = " << mat.poisson_ratio << ", rho = " << mat.density
            << " kg/m^3\n";
      }
    for (unsigned int a = 0; a < properties.size(); ++a)
      for (unsigned int b = a; b < properties.size(); ++b)
        {
          const auto &c = properties(a, b);
          log << "  pair " << a << " " << b << ": Y_e = " << c.youngs_modulus
              << " Pa, G_e = " << c.shear_modulus
              << " Pa, e = " << c.restitution << " (normal dashpot "
              << c.normal_damping << "), mu = " << c.sliding_friction
              << ", mu_r = " << c.rolling_friction
              << (c.pull_off_per_radius > 0 ?
                    ", pull-off " + to_string(c.pull_off_per_radius) +
                      " N/m x R_e, range " + to_string(c.cohesion_outer_gap) +
                      " m" :
                    std::string())
              << "\n";
        }
    log << "  contact model: normal "
        << to_string(properties.model().normal_force) << ", tangential "
        << (properties.has_friction() ? "spring with history" : "off")
        << ", rolling " << to_string(properties.model().rolling_resistance)
        << ", cohesion " << (properties.model().cohesion ? "on" : "off")
        << "\n";
    for (unsigned int w = 0; w < dem->walls().size(); ++w)
      log << "  wall " << w << ": " << dem->walls()[w]->description()
          << (dem->walls()[w]->is_moving() ? " (moving)" : "") << "\n";
    log << "  " << dt_choice.report() << "\n";
    if (dt_choice.time_step > dt_choice.stable_limit)
      log
        << "  WARNING: the time step is above the stable limit (forced by Time/force time step)\n";
    else if (dt_choice.time_step > 0.5 * dt_choice.rayleigh_time_step ||
             dt_choice.contact_time / dt_choice.time_step < 10)
      log
        << "  note: fewer than 10 steps per contact or dt > dt_R/2: impacts are resolved coarsely\n";

    const double start = data.time.start_time, end = data.time.end_time;
    const double dt = dt_choice.time_step;

    // Outputs are opened only now: bad input has been refused before.
    SectionTimer timer;
    dem->set_timer(timer);
    const std::string checkpoints = data.checkpoint.directory.empty() ?
                                      data.output.directory + "/checkpoints" :
                                      data.checkpoint.directory;
    // a checkpoint directory that cannot be written would otherwise stop
    // rank 0 alone at the first checkpoint, long after the start
    if (data.checkpoint.interval > 0)
      prepare_output_directory(checkpoints,
                               data.checkpoint.directory.empty() ?
                                 "Output/directory" :
                                 "Checkpoint/directory",
                               comm);
    unsigned int waves_done   = 1;
    double       restart_time = start;
    double       previous_dt  = 0; // the interrupted run's, if stored
    if (data.checkpoint.restart)
      {
        // the scene's own particles only fixed the time step; the
        // checkpoint brings the particles of the interrupted run
        dem->particles().remove(
          std::vector<bool>(dem->particles().n_owned(), true));
        const CheckpointHeader header = read_checkpoint<dim>(checkpoints, *dem);
        next_id                       = header.next_id;
        waves_done                    = std::max(header.waves_done, 1u);
        if (inserter && !header.random_state.empty())
          {
            std::istringstream state(header.random_state);
            state >> inserter->random_engine();
          }
        restart_time = header.time;
        previous_dt  = header.time_step;
        log << "  restarted from " << checkpoints << " at t = " << header.time
            << " s, step " << header.step << ", "
            << dem->statistics().n_particles << " particles\n";
      }
    else
      dem->initialize(start);
    DEMOutput<dim> output(data.output, history_ids, comm);
    output.open(*dem, start, restart_time);
    if (!data.checkpoint.restart)
      output.write(*dem, dt, false, &timer);

    // The run ends after step n_steps. A restart with the time step of the
    // interrupted run keeps its count (exact continuation); one with another
    // time step (its checkpoint's time is not start + steps dt) counts the
    // steps left from the checkpoint's time.
    const unsigned long first_step = dem->n_steps();
    const bool          same_time_step =
      std::abs(restart_time - (start + first_step * dt)) < 0.01 * dt;
    const unsigned long n_steps =
      same_time_step ?
        static_cast<unsigned long>(std::ceil((end - start) / dt - 1e-9)) :
        first_step + static_cast<unsigned long>(
                       std::ceil((end - restart_time) / dt - 1e-9));
    if (!same_time_step)
      {
        log << "  the steps left are counted from t = " << restart_time
            << " s: ";
        if (previous_dt == 0)
          log << "the time step differs from the interrupted run's (its "
                 "mean: "
              << (restart_time - start) / first_step << " s)\n";
        else if (previous_dt != dt)
          log << "the time step differs from the interrupted run's ("
              << previous_dt << " s)\n";
        else
          log << "an earlier part of the run had another time step\n";
      }
    const unsigned long steps_left = n_steps - std::min(first_step, n_steps);
    log << "  " << steps_left << " steps to t = " << end << " s on "
        << dem->decomposition().n_ranks() << " rank(s)\n";
    // percent of the whole simulation, also after a restart
    ProgressReporter progress(log,
                              restart_time,
                              restart_time + steps_left * dt,
                              data.output.progress_interval,
                              start);
    OutputClock      waves(start + data.insertion.wave_interval,
                      data.insertion.wave_interval);
    OutputClock      checkpoint_clock(start + data.checkpoint.interval,
                                 data.checkpoint.interval);
    if (data.checkpoint.restart)
      {
        waves.due(restart_time, 0);
        checkpoint_clock.due(restart_time, 0);
      }
    const auto save = [&]() {
      SectionTimer::Scope scope(&timer, "checkpoint");
      CheckpointHeader    header;
      header.next_id    = next_id;
      header.waves_done = waves_done;
      header.time_step  = dt;
      if (inserter)
        {
          std::ostringstream state;
          state << inserter->random_engine();
          header.random_state = state.str();
        }
      write_checkpoint<dim>(checkpoints, *dem, header, data.checkpoint.keep);
    };
    while (dem->n_steps() < n_steps)
      {
        dem->step(dt);
        if (inserter && waves_done < data.insertion.waves &&
            waves.due(dem->time(), dt))
          {
            insert_wave();
            ++waves_done;
          }
        const bool final = dem->n_steps() == n_steps;
        output.write(*dem, dt, final, &timer);
        if (data.checkpoint.interval > 0 &&
            (checkpoint_clock.due(dem->time(), dt) || final))
          save();
        progress.update(dem->n_steps(), dem->time());
      }
    if (data.output.progress_interval > 0)
      progress.finish(dem->n_steps(), dem->time());
    if (data.layer.enabled)
      analyze_spread_layer();

    log << "  neighbour list builds: " << dem->contact_detection().n_builds()
        << ", particles lost: " << dem->n_lost() << "\n";
    if (data.output.timer_summary)
      timer.print_summary(log, comm);
  }



  template <int dim>
  void
  DEMScene<dim>::insert_wave()
  {
    // the particles near the region, from all ranks, so that every rank
    // draws the same wave
    const auto  &p = dem->particles();
    const double margin =
      inserter->max_diameter() + 2 * dem->contact_detection().skin();
    std::vector<double> local;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      {
        bool near = true;
        for (int d = 0; d < dim; ++d)
          near = near &&
                 p.position[i][d] >
                   inserter->region_lower()[d] - margin - p.radius[i] &&
                 p.position[i][d] <
                   inserter->region_upper()[d] + margin + p.radius[i];
        if (near)
          {
            for (int d = 0; d < dim; ++d)
              local.push_back(p.position[i][d]);
            local.push_back(p.radius[i]);
          }
      }
    std::vector<std::pair<Point<dim>, double>> existing;
    for (const auto &part : Utilities::MPI::all_gather(comm, local))
      for (std::size_t k = 0; k + dim < part.size() + 1; k += dim + 1)
        {
          Point<dim> x;
          for (int d = 0; d < dim; ++d)
            x[d] = part[k + d];
          existing.emplace_back(x, part[k + dim]);
        }
    std::string shortfall;
    const auto  specs = inserter->insert(existing, dem->walls(), shortfall);
    if (!shortfall.empty())
      log << "  note at t = " << dem->time() << " s: " << shortfall << "\n";
    dem->add_particles(Utilities::MPI::this_mpi_process(comm) == 0 ?
                         specs :
                         std::vector<ParticleSpec<dim>>(),
                       next_id);
    next_id += specs.size();
  }



  template <int dim>
  void
  DEMScene<dim>::analyze_spread_layer()
  {
    const auto  &domain        = dem->decomposition().geometry();
    const double lower         = dim == 3 ? domain.lower[1] : 0,
                 upper         = dim == 3 ? domain.upper[1] : 0;
    const std::string  profile = data.output.directory + "/layer_profile.csv";
    const LayerMetrics m       = analyze_layer<dim>(dem->particles(),
                                              data.layer,
                                              lower,
                                              upper,
                                              profile,
                                              comm);
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    IO::CSVWriter metrics(data.output.directory + "/layer_metrics.csv",
                          {"time",
                           "x_min",
                           "x_max",
                           "layer_height",
                           "packing_fraction",
                           "mean_surface_height",
                           "surface_height_deviation",
                           "uncovered_fraction",
                           "particles_in_layer"});
    metrics.add_row({dem->time(),
                     data.layer.x_min,
                     data.layer.x_max,
                     data.layer.layer_height,
                     m.packing_fraction,
                     m.mean_height,
                     m.height_deviation,
                     m.uncovered_fraction,
                     double(m.particles)});
    log << "  spread layer over x = " << data.layer.x_min << " .. "
        << data.layer.x_max << " m, height " << data.layer.layer_height
        << " m: packing fraction " << m.packing_fraction << ", surface height "
        << m.mean_height << " +- " << m.height_deviation << " m, uncovered "
        << 100 * m.uncovered_fraction << "% of the substrate, " << m.particles
        << " particles (layer_metrics.csv, layer_profile.csv)\n";
    if (data.layer.plot)
      {
        const std::string script =
          std::string(MELTDEM_SOURCE_DIR) + "/scripts/plot_layer_profile.py";
        const std::string command = "/usr/bin/python3 " + script + " " +
                                    profile + " " + data.output.directory +
                                    "/layer_profile.png > /dev/null 2>&1";
        if (std::system(command.c_str()) != 0)
          log
            << "  note: layer_profile.png not written (needs /usr/bin/python3 with matplotlib and "
            << script << ")\n";
      }
  }



  template class DEMScene<2>;


  template class DEMScene<3>;
} // namespace MeltDEM::DEM

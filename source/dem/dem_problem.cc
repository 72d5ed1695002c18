#include <meltdem/core/atomic_file.h>
#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/core/progress_reporter.h>
#include <meltdem/core/section_timer.h>
#include <meltdem/dem/dem_output.h>
#include <meltdem/dem/dem_problem.h>
#include <meltdem/io/csv.h>
#include <meltdem/io/particle_vtu_writer.h>

#include <deal.II/base/utilities.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace MeltDEM::DEM
{
  template <int dim>
  DEMProblem<dim>::DEMProblem(const DEMSceneData &scene_data,
                              std::ostream       &log,
                              const MPI_Comm      comm)
    : data(scene_data)
    , log(log)
    , comm(comm)
  {
    data.time.check("Time");
    data.checkpoint.check("Checkpoint");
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
    layer_times =
      data.layer_density.check("Layer density",
                               dim == 3 ? settings.domain.length(1) : 0.,
                               data.walls.size());
    data.repose_angle.check("Repose angle");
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
            std::max(wall_speed, wall->get_motion().max_speed(diagonal));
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

    checkpoints = data.checkpoint.location(data.output.directory);
    if (data.checkpoint.restart)
      {
        dem->particles().remove(
          std::vector<bool>(dem->particles().n_owned(), true));
        resume_scene(read_checkpoint<dim>(checkpoints, *dem));
      }
  }



  template <int dim>
  void
  DEMProblem<dim>::print_header() const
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
              << (properties.model().rolling_resistance ==
                      RollingResistanceModel::epsd ?
                    " (rolling dashpot eta_r = " +
                      to_string(c.rolling_damping) + ", x " +
                      to_string(c.rolling_damping_at_limit) + " at the limit)" :
                    std::string())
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
  }



  template <int dim>
  TimeControl
  DEMProblem<dim>::time_control() const
  {
    return TimeControl(data.time.start_time,
                       data.time.end_time,
                       EndTimeRule::whole_steps);
  }



  template <int dim>
  void
  DEMProblem<dim>::resume_scene(const CheckpointHeader &header)
  {
    next_id    = header.next_id;
    waves_done = std::max(header.waves_done, 1u);
    if (inserter && !header.random_state.empty())
      {
        std::istringstream state(header.random_state);
        state >> inserter->random_engine();
      }
    restart_time          = header.time;
    previous_dt           = header.time_step;
    restart_layer_volumes = header.layer_volumes;
    restarted             = true;
  }



  template <int dim>
  void
  DEMProblem<dim>::load_state(CheckpointReader &reader)
  {
    // the scene's own particles only fixed the time step; the checkpoint
    // brings the particles of the interrupted run
    dem->particles().remove(
      std::vector<bool>(dem->particles().n_owned(), true));
    resume_scene(load_dem_state<dim>(reader, *dem));
  }



  template <int dim>
  void
  DEMProblem<dim>::start()
  {
    print_header();
    const double start = data.time.start_time;
    const double dt    = dt_choice.time_step;

    // Outputs are opened only now: bad input has been refused before.
    dem->set_timer(timers);
    // a checkpoint directory that cannot be written would otherwise stop
    // rank 0 alone at the first checkpoint, long after the start
    if (data.checkpoint.interval > 0)
      prepare_output_directory(checkpoints,
                               data.checkpoint.directory.empty() ?
                                 "Output/directory" :
                                 "Checkpoint/directory",
                               comm);
    if (restarted)
      log << "  restarted from " << checkpoints << " at t = " << restart_time
          << " s, step " << dem->n_steps() << ", "
          << dem->statistics().n_particles << " particles\n";
    else
      dem->initialize(start);
    output = std::make_unique<DEMOutput<dim>>(data.output, history_ids, comm);
    output->open(*dem, start, restarted ? restart_time : start, dt);
    if (data.layer_density.enabled)
      {
        const auto &domain = dem->decomposition().geometry();
        layer_meter        = std::make_unique<LayerDensityMeter<dim>>(
          data.layer_density,
          layer_times,
          data.output.directory,
          dim == 3 ? domain.lower[1] : 0.,
          dim == 3 ? domain.upper[1] : 0.,
          domain.upper[dim - 1],
          restarted ? restart_time : -1.,
          comm);
        if (restarted)
          layer_meter->resume_volumes(restart_layer_volumes);
      }
    if (!restarted)
      output->write(*dem, dt, false, &timers);

    TimeControl control = time_control();
    control.fix_step_count(dem->time(), dem->n_steps(), dt);
    if (control.restarted_off_grid())
      {
        log << "  the steps left are counted from t = " << restart_time
            << " s: ";
        const unsigned long first_step = dem->n_steps();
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
    const unsigned long steps_left =
      control.last_step() - std::min(dem->n_steps(), control.last_step());
    log << "  " << steps_left << " steps to t = " << data.time.end_time
        << " s on " << dem->decomposition().n_ranks() << " rank(s)\n";
    waves = OutputClock(start + data.insertion.wave_interval,
                        data.insertion.wave_interval);
    checkpoint_clock =
      OutputClock(start + data.checkpoint.interval, data.checkpoint.interval);
    if (restarted)
      {
        waves.due(restart_time, dt);
        checkpoint_clock.due(restart_time, dt);
      }
  }



  template <int dim>
  void
  DEMProblem<dim>::advance(const double dt)
  {
    dem->step(dt);
    last_dt = dt;
    if (layer_meter && layer_meter->due(dem->time(), dt))
      log << layer_meter->measure(dem->particles(), dem->walls(), dem->time());
    if (dt > dt_choice.stable_limit && dt_choice.expected_speed > 0)
      check_forced_step_energy();
    if (inserter && waves_done < data.insertion.waves &&
        waves.due(dem->time(), dt))
      {
        insert_wave();
        ++waves_done;
      }
  }



  template <int dim>
  void
  DEMProblem<dim>::check_forced_step_energy() const
  {
    const auto &p     = dem->particles();
    double      v2max = 0;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      v2max = std::max(v2max, p.velocity[i].norm_square());
    v2max              = Utilities::MPI::max(v2max, comm);
    const double bound = forced_step_speed_factor * dt_choice.expected_speed;
    if (v2max > bound * bound)
      {
        std::ostringstream message;
        message << "at t = " << dem->time() << " s (step " << dem->n_steps()
                << ") a particle moves at " << std::sqrt(v2max)
                << " m/s, more than " << forced_step_speed_factor
                << " times the expected maximum speed "
                << dt_choice.expected_speed
                << " m/s (its kinetic energy per mass beyond "
                << forced_step_speed_factor * forced_step_speed_factor
                << " v_max^2/2): the forced time step " << dt_choice.time_step
                << " s above the stable limit " << dt_choice.stable_limit
                << " s makes the integration unstable. Use Time/time step <= "
                << dt_choice.stable_limit
                << " s (or 0 for the automatic choice).";
        throw SimulationError(message.str());
      }
  }



  template <int dim>
  unsigned int
  DEMProblem<dim>::advance_to(const double t)
  {
    const double span = t - dem->time();
    if (!(span > 0))
      return 0;
    const unsigned int n = static_cast<unsigned int>(
      std::ceil(span / dt_choice.time_step * (1 - 1e-12)));
    const double dt = span / n;
    for (unsigned int k = 0; k < n; ++k)
      {
        advance(dt);
        postprocess(false);
      }
    return n;
  }



  template <int dim>
  void
  DEMProblem<dim>::postprocess(const bool final)
  {
    output->write(*dem,
                  last_dt > 0 ? last_dt : dt_choice.time_step,
                  final,
                  &timers);
  }



  template <int dim>
  bool
  DEMProblem<dim>::checkpoint_due(const bool final)
  {
    const double dt = last_dt > 0 ? last_dt : dt_choice.time_step;
    return data.checkpoint.interval > 0 &&
           (checkpoint_clock.due(dem->time(), dt) || final);
  }



  template <int dim>
  CheckpointHeader
  DEMProblem<dim>::scene_header() const
  {
    CheckpointHeader header;
    header.next_id    = next_id;
    header.waves_done = waves_done;
    header.time_step  = dt_choice.time_step;
    if (layer_meter)
      header.layer_volumes = layer_meter->volumes();
    if (inserter)
      {
        std::ostringstream state;
        state << inserter->random_engine();
        header.random_state = state.str();
      }
    return header;
  }



  template <int dim>
  void
  DEMProblem<dim>::save()
  {
    SectionTimer::Scope scope(&timers, "checkpoint");
    write_checkpoint<dim>(checkpoints,
                          *dem,
                          scene_header(),
                          data.checkpoint.keep);
  }



  template <int dim>
  void
  DEMProblem<dim>::save_state(CheckpointWriter &writer) const
  {
    save_dem_state<dim>(writer, *dem, scene_header());
  }



  template <int dim>
  void
  DEMProblem<dim>::finish()
  {
    if (data.layer.enabled)
      analyze_spread_layer();
    if (data.repose_angle.enabled)
      measure_heap();
    if (layer_meter && !layer_meter->plot())
      log << "  note: layer_density.png not written (needs /usr/bin/python3 "
             "with matplotlib and scripts/plot_layer_density.py)\n";
    log << "  neighbour list builds: " << dem->contact_detection().n_builds()
        << ", particles lost: " << dem->n_lost() << "\n";
    if (data.output.timer_summary)
      timers.print_summary(log, comm);
  }



  template <int dim>
  void
  DEMProblem<dim>::insert_wave()
  {
    // the particles near the region, from all ranks, so that every rank
    // draws the same wave; with their periodic images, as a region that
    // reaches a periodic face meets the particles beyond it
    const auto  &p = dem->particles();
    const double margin =
      inserter->max_diameter() + 2 * dem->contact_detection().skin();
    const std::vector<Point<dim>> positions(p.position.begin(),
                                            p.position.begin() + p.n_owned());
    const std::vector<double>     radii(p.radius.begin(),
                                    p.radius.begin() + p.n_owned());
    std::vector<double>           local;
    for (const auto &[x, r] :
         particles_near_region<dim>(positions,
                                    radii,
                                    dem->decomposition().geometry(),
                                    inserter->region_lower(),
                                    inserter->region_upper(),
                                    margin))
      {
        for (int d = 0; d < dim; ++d)
          local.push_back(x[d]);
        local.push_back(r);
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
  DEMProblem<dim>::analyze_spread_layer()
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
    if (data.layer.measured_packing > 0)
      log << "  measured packing fraction " << data.layer.measured_packing
          << " +- " << data.layer.measured_uncertainty
          << (data.layer.measured_source.empty() ?
                "" :
                " (" + data.layer.measured_source + ")")
          << ": this layer's differs by "
          << m.packing_fraction - data.layer.measured_packing << "\n";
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



  template <int dim>
  void
  DEMProblem<dim>::measure_heap()
  {
    const auto       &domain = dem->decomposition().geometry();
    const ReposeAngle a =
      measure_repose_angle<dim>(dem->particles(),
                                data.repose_angle,
                                dim == 3 ? domain.lower[1] : 0.,
                                dim == 3 ? domain.upper[1] : 0.,
                                data.output.directory + "/repose_profile.csv",
                                comm);
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    IO::CSVWriter csv(data.output.directory + "/repose_angle.csv",
                      {"time",
                       "heap_height",
                       "peak_x",
                       "left_angle",
                       "right_angle",
                       "mean_angle",
                       "left_rms_residual",
                       "right_rms_residual",
                       "left_points",
                       "right_points"});
    csv.add_row({dem->time(),
                 a.height,
                 a.peak,
                 a.left,
                 a.right,
                 a.mean,
                 a.left_residual,
                 a.right_residual,
                 double(a.left_points),
                 double(a.right_points)});
    log << "  heap: height " << a.height << " m at x = " << a.peak
        << " m, angle of repose " << a.mean << " deg (left " << a.left
        << ", right " << a.right
        << " deg; repose_angle.csv, repose_profile.csv)\n";
    if (a.left_points < 3 || a.right_points < 3)
      log << "  warning: a flank of the heap has fewer than 3 samples between "
          << data.repose_angle.lower_fraction << " and "
          << data.repose_angle.upper_fraction << " of its height (left "
          << a.left_points << ", right " << a.right_points
          << "): its angle is 0 and the mean is the other flank's. Widen "
             "'Repose angle/x min' .. 'x max' over the whole heap, or refine "
             "'resolution'.\n";
  }



  template <int dim>
  void
  run_dem_scene(const DEMSceneData          &data,
                std::ostream                &log,
                const MPI_Comm               comm,
                const std::function<void()> &before_output)
  {
    DEMProblem<dim> problem(data, log, comm);
    check_time_stepping(problem);
    if (before_output)
      before_output();
    run_time_loop(problem, log, data.output.progress_interval);
  }



  template class DEMProblem<2>;
  template class DEMProblem<3>;
  template void
  run_dem_scene<2>(const DEMSceneData &,
                   std::ostream &,
                   const MPI_Comm,
                   const std::function<void()> &);
  template void
  run_dem_scene<3>(const DEMSceneData &,
                   std::ostream &,
                   const MPI_Comm,
                   const std::function<void()> &);
} // namespace MeltDEM::DEM

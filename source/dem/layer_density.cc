#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/dem/column_grid.h>
#include <meltdem/dem/layer_density.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace MeltDEM::DEM
{
  void
  LayerDensityData::add_parameters(ParameterHandler &prm)
  {
    prm.add_parameter("enabled",
                      enabled,
                      "Measure the layers of a multi-layer spreading rig "
                      "(layer_density.csv).");
    prm.add_parameter("x min",
                      x_min,
                      "Start of the measuring plate along the track [m].");
    prm.add_parameter("x max",
                      x_max,
                      "End of the measuring plate along the track [m].");
    prm.add_parameter("layer thickness",
                      layer_thickness,
                      "Drop of the measuring plate before each layer [m].");
    prm.add_parameter("measure times",
                      measure_times,
                      "Increasing times t_0, t_1, ... [s] at which the "
                      "particles over the plate are measured: t_0 after the "
                      "base layer, t_k after layer k (before the plate drops "
                      "again).");
    prm.add_parameter("plate wall",
                      plate_wall,
                      "Index of the wall that is the measuring plate (its top "
                      "is the surface where no particle lies).");
    prm.add_parameter("resolution",
                      resolution,
                      "Spacing of the surface sampling grid [m].");
    prm.add_parameter(
      "measured densities",
      measured_densities,
      "Measured layer relative densities LRD_1, LRD_2, ... of the rig the "
      "scene models (comma separated, may be empty), printed beside the "
      "run's; e.g. 0.552, 0.601 for the first layers of Gaboriault et al.");
    prm.add_parameter(
      "plot",
      plot,
      "Also write layer_density.png (runs /usr/bin/python3 with matplotlib).");
  }



  std::vector<double>
  LayerDensityData::check(const std::string &section,
                          const double       width,
                          const unsigned int n_walls) const
  {
    if (!enabled)
      return {};
    const auto name = [&](const std::string &p) {
      return "parameter '" + section + "/" + p + "'";
    };
    check_input(std::isfinite(x_min) && std::isfinite(x_max) && x_min < x_max,
                "parameters '" + section + "/x min' and 'x max'",
                "x min = " + to_string(x_min) + ", x max = " + to_string(x_max),
                "finite values with x min < x max [m]");
    for (const auto &[p, value] :
         {std::pair<const char *, double>{"layer thickness", layer_thickness},
          std::pair<const char *, double>{"resolution", resolution}})
      check_input(std::isfinite(value) && value > 0,
                  name(p),
                  to_string(value),
                  "a finite length > 0 [m]");
    check_input(plate_wall < n_walls,
                name("plate wall"),
                "wall " + std::to_string(plate_wall) + " does not exist",
                "an index below 'Walls/number of walls' = " +
                  std::to_string(n_walls));
    const double columns = std::ceil((x_max - x_min) / resolution) *
                           std::max(1., std::ceil(width / resolution));
    check_input(columns <= double(1 << 28),
                name("resolution"),
                to_string(columns) + " surface columns",
                "at most 2^28 columns over the plate");
    std::vector<double> times;
    for (const std::string &item : split_list(measure_times))
      {
        const double t = to_number(item);
        check_input(std::isfinite(t) && (times.empty() || t > times.back()),
                    name("measure times"),
                    "'" + item + "' is not a finite time after the previous",
                    "increasing times t_0, t_1, ... [s]");
        times.push_back(t);
      }
    check_input(times.size() >= 2,
                name("measure times"),
                std::to_string(times.size()) + " time(s) given",
                "t_0 after the base layer and at least one layer time");
    measured(section);
    return times;
  }



  std::vector<double>
  LayerDensityData::measured(const std::string &section) const
  {
    std::vector<double> values;
    for (const std::string &item : split_list(measured_densities))
      {
        const double value = to_number(item);
        check_input(value > 0 && value <= 1,
                    "parameter '" + section + "/measured densities'",
                    "'" + item + "' is not a density in (0, 1]",
                    "measured layer relative densities 0 < LRD <= 1 of "
                    "layers 1, 2, ..., comma separated");
        values.push_back(value);
      }
    return values;
  }



  template <int dim>
  PlateMeasure
  measure_plate(const ParticleStore<dim> &p,
                const Wall<dim>          &plate,
                const double              x_min,
                const double              x_max,
                const double              width_lower,
                const double              width_upper,
                const double              resolution,
                const double              probe_height,
                const MPI_Comm            comm)
  {
    const int           up = dim - 1; // height direction
    std::vector<double> local;        // x, (y), z, r of the counted particles
    double              volume = 0;
    for (unsigned int i = 0; i < p.n_owned(); ++i)
      {
        const double x = p.position[i][0];
        if (x < x_min || x > x_max)
          continue;
        const double r = p.radius[i];
        volume += dim == 3 ? 4. / 3. * M_PI * r * r * r : M_PI * r * r;
        for (int d = 0; d < dim; ++d)
          local.push_back(p.position[i][d]);
        local.push_back(r);
      }
    PlateMeasure m;
    m.volume         = Utilities::MPI::sum(volume, comm);
    const auto parts = Utilities::MPI::gather(comm, local, 0);
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return m;

    const unsigned int nx =
      std::max(1, static_cast<int>(std::ceil((x_max - x_min) / resolution)));
    const unsigned int ny =
      dim == 3 ? std::max(1,
                          static_cast<int>(std::ceil(
                            (width_upper - width_lower) / resolution))) :
                 1;
    const double hx = (x_max - x_min) / nx,
                 hy = dim == 3 ? (width_upper - width_lower) / ny : 0;
    const ColumnGrid grid{x_min, hx, nx, width_lower, hy, ny};
    // plate top under each column: probe_height - phi(column at probe_height)
    std::vector<double> height(nx * ny);
    for (unsigned int i = 0; i < nx; ++i)
      for (unsigned int j = 0; j < ny; ++j)
        {
          Point<dim> x;
          x[0] = x_min + (i + 0.5) * hx;
          if (dim == 3)
            x[1] = width_lower + (j + 0.5) * hy;
          x[up] = probe_height;
          Tensor<1, dim> normal;
          height[i * ny + j] = probe_height - plate.distance(x, normal);
        }
    for (const auto &part : parts)
      for (std::size_t k = 0; k + dim < part.size(); k += dim + 1)
        {
          ++m.particles;
          const double x = part[k], z = part[k + up], r = part[k + dim];
          const double y = dim == 3 ? part[k + 1] : 0;
          grid.for_each_under<dim>(
            x,
            y,
            r,
            [&](const std::size_t col, const double rho2) {
              height[col] = std::max(height[col], z + std::sqrt(r * r - rho2));
            });
        }
    const double n = double(nx) * ny;
    for (const double h : height)
      m.mean_height += h / n;
    for (const double h : height)
      m.roughness += (h - m.mean_height) * (h - m.mean_height) / n;
    m.roughness = std::sqrt(m.roughness);
    return m;
  }



  namespace
  {
    const std::vector<std::string> layer_density_columns = {
      "time",
      "layer",
      "particle_volume",
      "layer_relative_density",
      "cumulative_density",
      "mean_surface_height",
      "surface_roughness",
      "particles_over_plate"};
  }



  template <int dim>
  LayerDensityMeter<dim>::LayerDensityMeter(const LayerDensityData    &data,
                                            const std::vector<double> &times,
                                            const std::string &directory,
                                            const double       width_lower,
                                            const double       width_upper,
                                            const double       probe_height,
                                            const double       restart_time,
                                            const MPI_Comm     comm)
    : data(data)
    , times(times)
    , measured(data.measured("Layer density"))
    , width_lower(width_lower)
    , width_upper(width_upper)
    , probe_height(probe_height)
    , comm(comm)
    , csv_name(directory + "/layer_density.csv")
  {
    unsigned int done = 0;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        if (restart_time < 0)
          csv.open(csv_name, layer_density_columns);
        else
          {
            csv.resume(csv_name, layer_density_columns, restart_time);
            // the measures before the restart give V_0 and V_{k-1}
            if (std::filesystem::exists(csv_name))
              {
                const IO::CSVTable table = IO::read_csv(csv_name);
                const int          v     = table.column("particle_volume");
                done                     = table.rows.size();
                if (done > 0 && v >= 0)
                  {
                    base_volume = table.rows.front()[v];
                    last_volume = table.rows.back()[v];
                  }
              }
          }
      }
    next = Utilities::MPI::broadcast(comm, done, 0);
  }



  template <int dim>
  std::vector<double>
  LayerDensityMeter<dim>::volumes() const
  {
    if (next == 0)
      return {};
    return {base_volume, last_volume};
  }



  template <int dim>
  void
  LayerDensityMeter<dim>::resume_volumes(const std::vector<double> &volumes)
  {
    if (volumes.size() == 2 && next > 0)
      {
        base_volume = volumes[0];
        last_volume = volumes[1];
      }
  }



  template <int dim>
  bool
  LayerDensityMeter<dim>::due(const double t, const double dt) const
  {
    return next < times.size() && t >= times[next] - 0.5 * dt;
  }



  template <int dim>
  std::string
  LayerDensityMeter<dim>::measure(
    const ParticleStore<dim>                      &particles,
    const std::vector<std::unique_ptr<Wall<dim>>> &walls,
    const double                                   t)
  {
    const PlateMeasure m = measure_plate<dim>(particles,
                                              *walls[data.plate_wall],
                                              data.x_min,
                                              data.x_max,
                                              width_lower,
                                              width_upper,
                                              data.resolution,
                                              probe_height,
                                              comm);
    const unsigned int k = next++;
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return "";
    const double area =
      (data.x_max - data.x_min) * (dim == 3 ? width_upper - width_lower : 1.);
    const double layer_volume = data.layer_thickness * area;
    double       lrd = 0, cumulative = 0;
    if (k == 0)
      base_volume = m.volume;
    else
      {
        lrd        = (m.volume - last_volume) / layer_volume;
        cumulative = (m.volume - base_volume) / (k * layer_volume);
      }
    last_volume = m.volume;
    csv.add_row({t,
                 double(k),
                 m.volume,
                 lrd,
                 cumulative,
                 m.mean_height,
                 m.roughness,
                 double(m.particles)});
    std::ostringstream line;
    line << "  layer " << k << " at t = " << t << " s: ";
    if (k == 0)
      line << "base layer, " << m.particles << " particles over the plate";
    else
      {
        line << "layer relative density " << lrd;
        if (k <= measured.size())
          line << " (measured " << measured[k - 1] << ")";
        line << ", cumulative " << cumulative;
      }
    line << ", surface roughness " << m.roughness << " m ("
         << "layer_density.csv)\n";
    return line.str();
  }



  template <int dim>
  bool
  LayerDensityMeter<dim>::plot() const
  {
    if (!data.plot || Utilities::MPI::this_mpi_process(comm) != 0)
      return true;
    const std::string script =
      std::string(MELTDEM_SOURCE_DIR) + "/scripts/plot_layer_density.py";
    const std::string png = csv_name.substr(0, csv_name.size() - 4) + ".png";
    const std::string command = "/usr/bin/python3 " + script + " " + csv_name +
                                " " + png + " > /dev/null 2>&1";
    return std::system(command.c_str()) == 0;
  }



  template class LayerDensityMeter<2>;
  template class LayerDensityMeter<3>;
  template PlateMeasure
  measure_plate<2>(const ParticleStore<2> &,
                   const Wall<2> &,
                   const double,
                   const double,
                   const double,
                   const double,
                   const double,
                   const double,
                   const MPI_Comm);
  template PlateMeasure
  measure_plate<3>(const ParticleStore<3> &,
                   const Wall<3> &,
                   const double,
                   const double,
                   const double,
                   const double,
                   const double,
                   const double,
                   const MPI_Comm);
} // namespace MeltDEM::DEM

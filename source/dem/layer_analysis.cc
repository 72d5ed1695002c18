#include <meltdem/core/exceptions.h>
#include <meltdem/dem/column_grid.h>
#include <meltdem/dem/layer_analysis.h>
#include <meltdem/io/csv.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>

namespace MeltDEM::DEM
{
  void
  LayerAnalysisData::add_parameters(ParameterHandler &prm)
  {
    prm.add_parameter("enabled",
                      enabled,
                      "Analyse the spread layer at the end of the run.");
    prm.add_parameter("x min",
                      x_min,
                      "Start of the analysed part of the track [m].");
    prm.add_parameter("x max",
                      x_max,
                      "End of the analysed part of the track [m].");
    prm.add_parameter(
      "layer height",
      layer_height,
      "Top of the layer above the substrate (the blade gap) [m].");
    prm.add_parameter("bin width",
                      bin_width,
                      "Width of the profile bins along the track [m].");
    prm.add_parameter(
      "resolution",
      resolution,
      "Spacing of the sampling grid [m] (a tenth of the smallest diameter or finer).");
    prm.add_parameter(
      "plot",
      plot,
      "Also write layer_profile.png (runs /usr/bin/python3 with matplotlib).");
    prm.add_parameter("measured packing fraction",
                      measured_packing,
                      "A measured packing fraction that the log prints "
                      "beside the layer's, with the difference (0: none).",
                      Patterns::Double(0, 1));
    prm.add_parameter("measured uncertainty",
                      measured_uncertainty,
                      "Its uncertainty (+-), printed with it.",
                      Patterns::Double(0, 1));
    prm.add_parameter("measured source",
                      measured_source,
                      "Where it comes from (printed with it).");
  }



  void
  LayerAnalysisData::check(const std::string &section, const double width) const
  {
    if (!enabled)
      return;
    check_input(std::isfinite(x_min) && std::isfinite(x_max) && x_min < x_max,
                "parameters '" + section + "/x min' and 'x max'",
                "x min = " + to_string(x_min) + ", x max = " + to_string(x_max),
                "finite values with x min < x max [m]");
    const std::pair<const char *, double> lengths[] = {
      {"layer height", layer_height},
      {"bin width", bin_width},
      {"resolution", resolution}};
    for (const auto &[name, value] : lengths)
      check_input(std::isfinite(value) && value > 0,
                  "parameter '" + section + "/" + name + "'",
                  to_string(value),
                  "a finite length > 0 [m]");
    const double points =
      std::max(1., std::round((x_max - x_min) / resolution)) *
      std::max(1., std::round(width / resolution)) *
      std::max(1., std::round(layer_height / resolution));
    check_input(points <= 2147483648.,
                "parameter '" + section + "/resolution'",
                to_string(resolution) + " m samples the layer (" +
                  to_string(x_max - x_min) + " x " + to_string(width) + " x " +
                  to_string(layer_height) + " m) with " + to_string(points) +
                  " points",
                "a spacing that gives at most 2^31 points (one byte each)");
  }



  template <int dim>
  LayerMetrics
  analyze_layer(const ParticleStore<dim> &p,
                const LayerAnalysisData  &data,
                const double              width_lower,
                const double              width_upper,
                const std::string        &profile_csv,
                const MPI_Comm            comm)
  {
    const int    up = dim - 1; // height direction
    const double h = data.resolution, top = data.layer_height;
    // the particles that reach into the layer volume, on rank 0
    const auto parts = gather_track_particles<dim>(
      p,
      data.x_min,
      data.x_max,
      [top](const double z, const double r) { return z - r <= top; },
      comm);
    LayerMetrics m;
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return m;

    const ColumnGrid   grid = ColumnGrid::spanning<dim>(data.x_min,
                                                      data.x_max,
                                                      width_lower,
                                                      width_upper,
                                                      h);
    const unsigned int nx = grid.nx, ny = grid.ny;
    const unsigned int nz = std::max(1, static_cast<int>(std::round(top / h)));
    const double       hx = grid.hx, hz = top / nz;
    std::vector<float> height(nx * ny, 0.f);
    std::vector<unsigned char> solid(static_cast<std::size_t>(nx) * ny * nz, 0);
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
              const double cap = std::sqrt(r * r - rho2);
              height[col]      = std::max<float>(height[col], z + cap);
              const int k0 =
                std::max(0, static_cast<int>(std::floor((z - cap) / hz)));
              const int k1 =
                std::min<int>(nz - 1,
                              static_cast<int>(std::floor((z + cap) / hz)));
              for (int kk = k0; kk <= k1; ++kk)
                {
                  const double cz = (kk + 0.5) * hz;
                  if (std::abs(cz - z) < cap)
                    solid[col * nz + kk] = 1;
                }
            });
        }

    // profile per bin, and the totals
    const unsigned int per_bin =
      std::max(1, static_cast<int>(std::round(data.bin_width / hx)));
    std::vector<double> line_height(nx, 0.);
    double              solid_total = 0, uncovered = 0;
    IO::CSVWriter       csv(
      profile_csv,
      {"x", "surface_height", "packing_fraction", "uncovered_fraction"});
    double       bin_height = 0, bin_solid = 0, bin_uncovered = 0;
    unsigned int bin_columns = 0;
    for (unsigned int i = 0; i < nx; ++i)
      {
        for (unsigned int j = 0; j < ny; ++j)
          {
            const std::size_t col = static_cast<std::size_t>(i) * ny + j;
            line_height[i] += height[col] / ny;
            const bool covered = height[col] > 0;
            uncovered += covered ? 0 : 1;
            bin_uncovered += covered ? 0 : 1;
            unsigned int filled = 0;
            for (unsigned int kk = 0; kk < nz; ++kk)
              filled += solid[col * nz + kk];
            solid_total += filled;
            bin_solid += filled;
          }
        bin_height += line_height[i];
        ++bin_columns;
        if (bin_columns == per_bin || i + 1 == nx)
          {
            csv.add_row({data.x_min + (i + 1 - 0.5 * bin_columns) * hx,
                         bin_height / bin_columns,
                         bin_solid / (double(bin_columns) * ny * nz),
                         bin_uncovered / (double(bin_columns) * ny)});
            bin_height = bin_solid = bin_uncovered = 0;
            bin_columns                            = 0;
          }
      }
    m.packing_fraction   = solid_total / (double(nx) * ny * nz);
    m.uncovered_fraction = uncovered / (double(nx) * ny);
    for (const double v : line_height)
      m.mean_height += v / nx;
    for (const double v : line_height)
      m.height_deviation += (v - m.mean_height) * (v - m.mean_height) / nx;
    m.height_deviation = std::sqrt(m.height_deviation);
    return m;
  }



  template LayerMetrics
  analyze_layer<2>(const ParticleStore<2> &,
                   const LayerAnalysisData &,
                   const double,
                   const double,
                   const std::string &,
                   const MPI_Comm);
  template LayerMetrics
  analyze_layer<3>(const ParticleStore<3> &,
                   const LayerAnalysisData &,
                   const double,
                   const double,
                   const std::string &,
                   const MPI_Comm);
} // namespace MeltDEM::DEM

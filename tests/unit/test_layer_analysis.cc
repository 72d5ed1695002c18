// The spread-layer measures against a layer whose values are known in
// closed form.
#include <meltdem/dem/layer_analysis.h>
#include <meltdem/dem/layer_density.h>
#include <meltdem/io/csv.h>

#include <filesystem>

#include "dem_test_helpers.h"
#include <catch2/catch.hpp>

using namespace MeltDEM;
using namespace MeltDEM::Testing;

TEST_CASE("Layer analysis of a square monolayer of spheres on the substrate",
          "[dem][layer]")
{
  // spheres of radius R on a square lattice of spacing 2R, resting on z = 0:
  // in the layer 0 < z < 2R the solid fraction is pi/6, the substrate is
  // uncovered outside the circles, 1 - pi/4, and the mean surface height is
  // (pi R^2 R + 2/3 pi R^3) / (4 R^2) = 5 pi R / 12.
  const double     R = 50e-6;
  ParticleStore<3> store;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 10; ++j)
      store.add(i * 10 + j,
                Point<3>((2 * i + 1) * R, (2 * j + 1) * R, R),
                R,
                4430,
                0);
  LayerAnalysisData data;
  data.x_min        = 0;
  data.x_max        = 40 * R;
  data.layer_height = 2 * R;
  data.bin_width    = 4 * R;
  data.resolution   = R / 25;
  const auto m      = analyze_layer(store,
                               data,
                               0.,
                               20 * R,
                               "layer_profile_test.csv",
                               MPI_COMM_SELF);
  CHECK(m.particles == 200);
  CHECK(relative_error(m.packing_fraction, M_PI / 6) < 0.01);
  // sampling the circle edges on a grid of R/25 costs about 0.5% absolute
  CHECK(std::abs(m.uncovered_fraction - (1 - M_PI / 4)) < 0.01);

  CHECK(relative_error(m.mean_height, 5 * M_PI * R / 12) < 0.01);
  // along the track the cross-track mean height is
  // h(s) = (2 R sqrt(R^2 - s^2) + pi/2 (R^2 - s^2)) / (2R), s the distance
  // from a row of centres; its standard deviation is 0.45547 R (quadrature)
  CHECK(relative_error(m.height_deviation, 0.45547 * R) < 0.02);
}



TEST_CASE("Layer density of a rig: two monolayers stacked on a lowered plate",
          "[dem][layer]")
{
  // The measuring plate (a box obstacle, top at z = -2R) carries a square
  // monolayer of spheres of radius R (spacing 2R) as its base; then the plate
  // drops by 2R and a second monolayer is stacked on the first: LRD_1 =
  // (200 spheres of 4/3 pi R^3) / (2R x plate area) = pi/6; the surface
  // heights follow in closed form from the spherical caps.
  const double     R = 50e-6, L = 40 * R, W = 20 * R;
  ParticleStore<3> store;
  const auto       add_layer = [&](const double z, const ParticleId first) {
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 10; ++j)
        store.add(first + i * 10 + j,
                  Point<3>((2 * i + 1) * R, (2 * j + 1) * R, z),
                  R,
                  4430,
                  0);
  };
  std::vector<std::unique_ptr<Wall<3>>> walls;
  walls.push_back(std::make_unique<BoxWall<3>>(
    Point<3>(0, -1, -1),
    Point<3>(L, 1, 0),
    WallSide::outside,
    0,
    WallMotion<3>::constant(Tensor<1, 3>({0, 0, -1}), {}, 1., 1. + 2 * R)));
  // outside the plate along x: neither counted nor sampled
  store.add(1000, Point<3>(L + 2 * R, R, R), R, 4430, 0);

  LayerDensityData data;
  data.enabled          = true;
  data.x_min            = 0;
  data.x_max            = L;
  data.layer_thickness  = 2 * R;
  data.plate_wall       = 0;
  data.resolution       = R / 25;
  data.plot             = false;
  const std::string dir = "layer_density_test";
  std::filesystem::create_directories(dir);
  LayerDensityMeter<3>
    meter(data, {0.5, 2.}, dir, 0., W, 10 * R, -1., MPI_COMM_SELF);

  const auto measure = [&]() {
    return measure_plate(store,
                         *walls[0],
                         0.,
                         L,
                         0.,
                         W,
                         data.resolution,
                         10 * R,
                         MPI_COMM_SELF);
  };

  // the plate at rest with its top at z = 0: an empty plate first
  walls[0]->set_time(0.);
  const PlateMeasure empty = measure();
  CHECK(empty.volume == 0);
  CHECK(std::abs(empty.mean_height) < 1e-12);
  CHECK(empty.roughness < 1e-12);

  add_layer(R, 0);
  CHECK(meter.due(0.5, 1e-3));
  meter.measure(store, walls, 0.5);
  const PlateMeasure base = measure();
  CHECK(relative_error(base.mean_height, 5 * M_PI * R / 12) < 0.01);
  // heights R + sqrt(R^2 - rho^2) on the discs, 0 between them: mean square
  // 17 pi R^2 / 24 over a cell of 4 R^2
  CHECK(relative_error(base.roughness,
                       R * std::sqrt(17 * M_PI / 24 - 25 * M_PI * M_PI / 144)) <
        0.01);
  CHECK(!meter.due(1.0, 1e-3));

  // the plate drops by 2R (moved between t = 1 and 1 + 2R), the first layer
  // with it, and a second layer lands on it
  walls[0]->set_time(2.);
  for (unsigned int i = 0; i < store.n_owned(); ++i)
    if (store.position[i][0] < L)
      store.position[i][2] -= 2 * R;
  add_layer(R, 200);
  CHECK(meter.due(2., 1e-3));
  meter.measure(store, walls, 2.);
  const PlateMeasure top = measure();
  CHECK(top.particles == 400);
  CHECK(relative_error(top.volume, 400 * 4. / 3. * M_PI * R * R * R) < 1e-12);
  // the second layer's caps above the first, the plate (now z = -2R)
  // between the columns: -2R (1 - pi/4) + 5/3 pi R^3 / (4 R^2)
  CHECK(relative_error(top.mean_height, -2 * R + 11 * M_PI * R / 12) < 0.01);

  const IO::CSVTable table = IO::read_csv(dir + "/layer_density.csv");
  REQUIRE(table.rows.size() == 2);
  const int lrd = table.column("layer_relative_density");
  const int cum = table.column("cumulative_density");
  CHECK(table.rows[0][lrd] == 0);
  // (the CSV keeps 10 significant digits)
  CHECK(relative_error(table.rows[1][lrd], M_PI / 6) < 1e-8);
  CHECK(relative_error(table.rows[1][cum], M_PI / 6) < 1e-8);
  std::filesystem::remove_all(dir);
}

// The spread-layer measures against a layer whose values are known in
// closed form.
#include <meltdem/dem/layer_analysis.h>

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

// The damping mass of the coupling (Coupling::FlowStepHistory) on a model of
// the lagged fluid response, F_h^{n+1} = F_0 - K v^n: measured from two
// steps, it turns the explicit exchange that diverges for K dt > 2 m + 4 m_v
// into one that converges to the terminal velocity, which it does not
// change.
#include <meltdem/coupling/flow_step_history.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

using namespace MeltDEM;

namespace
{
  struct ModelRun
  {
    double velocity = 0, largest_damping = 0;
    /// the largest |v| over the second half of the steps [m/s]
    double late_extreme = 0, late_least = 1e300;
    bool   finite = true;
  };

  /// A disk of mass m (virtual mass m_v) under gravity g (along y) in the
  /// model fluid, over @p steps flow steps of @p dt, its update as HeldLoads
  /// gives it: (m + m_v + D) dv / dt = m g + F_h + m_v a_ref.
  ModelRun
  run_model(const double       m,
            const double       m_v,
            const double       K,
            const double       F0,
            const double       dt,
            const unsigned int steps,
            const bool         with_damping,
            const double       noise = 0,
            const double       bound = std::numeric_limits<double>::infinity())
  {
    // the mask's sampling noise: a force uniform in [-noise, noise] [N]
    std::mt19937                           random(5);
    std::uniform_real_distribution<double> unit(-1., 1.);
    Coupling::FlowStepHistory<2>           history;
    const Tensor<1, 2>                     g({0., -9.81});
    Tensor<1, 2>                           v, v_old;
    ModelRun                               run;
    for (unsigned int n = 0; n < steps; ++n)
      {
        // the flow step saw v (the velocity at its start)
        const Tensor<1, 2> F({0., F0 - K * v[1] + noise * unit(random)});
        const double       D     = with_damping ?
                                     history.damping_mass(7, m, m_v, v, F, g, dt, bound) :
                                     0.;
        run.largest_damping      = std::max(run.largest_damping, D);
        const Tensor<1, 2> a_ref = n > 0 ? (v - v_old) / dt : Tensor<1, 2>();
        history.advance({7}, {v}, {AngularVector<2>()}, {F}, {D});
        v_old = v;
        v += dt * (m * g + F + m_v * a_ref) / (m + m_v + D);
        if (2 * n >= steps)
          {
            run.late_extreme = std::max(run.late_extreme, std::abs(v[1]));
            run.late_least   = std::min(run.late_least, std::abs(v[1]));
          }
        if (!std::isfinite(v[1]))
          {
            run.finite = false;
            break;
          }
      }
    run.velocity = v[1];
    return run;
  }
} // namespace

TEST_CASE("Damping mass: a stiff lagged drag, diverging explicitly, "
          "converges to the terminal velocity",
          "[coupling]")
{
  const double m = 3, m_v = 4, dt = 5e-3, F0 = 10;
  // K dt = 300: far beyond 2 m + 4 m_v = 22
  const double K        = 300 / dt;
  const double terminal = (F0 + m * -9.81) / K;

  const ModelRun explicit_run = run_model(m, m_v, K, F0, dt, 60, false);
  CHECK((!explicit_run.finite || std::abs(explicit_run.velocity) > 1e3));

  const ModelRun damped = run_model(m, m_v, K, F0, dt, 600, true);
  REQUIRE(damped.finite);
  // the measured response is K dt itself (two steps of the model)
  CHECK(damped.largest_damping == Approx(K * dt).epsilon(1e-9));
  // the steady motion is the physical one, and stays so once nothing more
  // is measured (D is kept: steps 300-600 to round-off)
  CHECK(damped.late_extreme == Approx(std::abs(terminal)).epsilon(1e-12));
  CHECK(damped.late_least == Approx(std::abs(terminal)).epsilon(1e-12));
}

TEST_CASE("Damping mass: a soft response measures nothing", "[coupling]")
{
  // K dt = 5 below m + 2 m_v = 11: the explicit exchange bears it and D
  // stays 0, so the particle's motion is that without the damping mass
  const double   m = 3, m_v = 4, dt = 5e-3, K = 5 / dt, F0 = 10;
  const ModelRun with    = run_model(m, m_v, K, F0, dt, 200, true);
  const ModelRun without = run_model(m, m_v, K, F0, dt, 200, false);
  CHECK(with.largest_damping == 0);
  CHECK(with.velocity == without.velocity);
  CHECK(with.velocity == Approx((F0 + m * -9.81) / K).epsilon(1e-9));
}

TEST_CASE("Damping mass: the force's sampling noise at terminal velocity "
          "measures nothing",
          "[coupling]")
{
  // a sphere in open fluid (m = 1.17 rho_f V, m_v = 2 rho_f V, rho_f V = 1,
  // drag K dt = 0.3) whose force carries noise of 2% of its weight, twice
  // what the mask gave at 6 cells per diameter (ten Cate E4): no response
  // is measured, D stays 0 and the particle keeps its terminal velocity
  // (before the gate D grew without bound on such noise)
  const double   m = 1.17, m_v = 2, dt = 4e-3, K = 0.3 / dt, F0 = 0.98 * 9.81;
  const double   noise    = 0.02 * m * 9.81;
  const ModelRun noisy    = run_model(m, m_v, K, F0, dt, 2000, true, noise);
  const double   terminal = (F0 + m * -9.81) / K;
  CHECK(noisy.largest_damping == 0);
  // the noise moves the velocity by at most about noise / K
  CHECK(std::abs(noisy.velocity - terminal) < 2 * noise / K);
}

TEST_CASE("Damping mass: a response above the penalty's bound measures "
          "nothing",
          "[coupling]")
{
  // the flow cannot answer a particle's own velocity more stiffly than the
  // penalty does with the fluid held still, rho_f V dt / eta: a larger
  // measured response is a neighbour's doing and gives no damping mass
  const double   m = 3, m_v = 4, dt = 5e-3, K = 300 / dt, F0 = 10;
  const ModelRun within = run_model(m, m_v, K, F0, dt, 100, true, 0, 400);
  CHECK(within.largest_damping == Approx(K * dt).epsilon(1e-9));
  const ModelRun above = run_model(m, m_v, K, F0, dt, 100, true, 0, 200);
  CHECK(above.largest_damping == 0);
}

TEST_CASE("Flow-step history: the entries of migrated particles reach their "
          "new owners, unchanged",
          "[coupling][mpi]")
{
  const MPI_Comm     comm = MPI_COMM_WORLD;
  const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
  const unsigned int n    = Utilities::MPI::n_mpi_processes(comm);
  // each rank holds ids rank and rank + 10; then every id moves to the rank
  // before (ids of rank + 1 owned here); on one rank nothing moves
  Coupling::FlowStepHistory<2> history;
  const auto                   f = [](const BodyId id) {
    return Tensor<1, 2>({double(id), 0.5});
  };
  history.advance({rank, rank + 10},
                  {f(rank), f(rank + 10)},
                  {AngularVector<2>(), AngularVector<2>()},
                  {2. * f(rank), 2. * f(rank + 10)},
                  {3., 4.});
  const unsigned int from = (rank + 1) % n;
  history.hand_over(comm, [&](const BodyId id) {
    return n == 1 ? id % 10 == 0 : (id % 10) % n == (rank + 1) % n;
  });
  // the ids of the rank after this one arrived here (on one rank: kept)
  const BodyId expected[2] = {from, from + 10};
  for (const BodyId id : expected)
    {
      const auto *e = history.find(id);
      REQUIRE(e != nullptr);
      CHECK(e->velocity[0] == f(id));
      CHECK(e->force == 2. * f(id));
      CHECK(e->damping_mass == (id < 10 ? 3. : 4.));
    }
  if (n > 1)
    {
      CHECK(history.find(rank) == nullptr);
      CHECK(history.find(rank + 10) == nullptr);
    }
}

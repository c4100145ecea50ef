// ctest-ranks: 1 2
// ctest-libs: anxfsi_coupling anxfsi_checkpoint
// ctest-timeout: 120
// The interface fixed-point machinery on model maps with a chosen spectrum
// (ModelFixedPoint), the vector split over the ranks: all accelerators find
// the same fixed point; IQN-ILS needs at most n + 1 updates on an
// n-dimensional affine map; Aitken converges where plain iteration
// diverges; failures throw with the documented messages, a solver failure
// on an update halves it first; a loop read back
// from a checkpoint continues exactly; IQN-ILS keeps at most its column
// cap, the oldest dropped first, and warns on near-dependent columns.
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/coupling/coupling_errors.h"
#include "anxfsi/coupling/coupling_loop.h"
#include "anxfsi/coupling/iqn_ils.h"
#include "anxfsi/coupling/model_fixed_point.h"
#include "anxfsi/coupling/utils.h"
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <optional>

using namespace anxfsi::coupling;

namespace
{
int rank()
{
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

CouplingParameters parameters(const std::string& method, double omega = 0.1)
{
  CouplingParameters p;
  p.method = coupling_method(method);
  p.omega = omega;
  p.tolerance = 1e-10;
  p.max_iterations = 400;
  p.iqn_filter = 1e-10;
  p.iqn_reuse = 0; // one step at a time: no past steps to reuse
  return p;
}

struct Outcome
{
  int iterations = 0;
  std::vector<double> x;
};

/// One step of the fixed point of `model` from x = 0.
Outcome solve(const ModelFixedPoint& model, const CouplingParameters& p)
{
  CouplingLoop loop(MPI_COMM_WORLD, p, model.num_nodes());
  Outcome run;
  run.x.assign(model.local_size(), 0.0);
  const CouplingSummary s =
      loop.solve(1, run.x, [&model](auto x, auto y) { model.apply(x, y); });
  run.iterations = s.iterations;
  return run;
}

double rms_difference(const std::vector<double>& a,
                      const std::vector<double>& b, std::int64_t n)
{
  std::vector<double> d(a.size());
  for (std::size_t j = 0; j < a.size(); ++j)
    d[j] = a[j] - b[j];
  return interface_rms_norm(MPI_COMM_WORLD, d, n);
}
} // namespace

TEST(CouplingFixedPoint, RmsNormCountsNodesNotComponents)
{
  // Every node carries the vector (1, 2, 2) of length 3: RMS = 3 on any
  // partition.
  const ModelFixedPoint model(MPI_COMM_WORLD, std::vector<double>(30, 0.0));
  std::vector<double> r(model.local_size());
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::int64_t begin = 30 * rank() / size;
  for (std::size_t j = 0; j < r.size(); ++j)
    r[j] = (begin + j) % 3 == 0 ? 1.0 : 2.0;
  EXPECT_NEAR(interface_rms_norm(MPI_COMM_WORLD, r, model.num_nodes()), 3.0,
              1e-14);
}

TEST(CouplingFixedPoint, AllMethodsReachTheSameFixedPoint)
{
  struct Case
  {
    std::string name;
    std::vector<double> lambda;
    double beta;
  };
  const std::vector<Case> cases{{"affine, lambda in [-0.95, 0.3]",
                                 ModelFixedPoint::spread(30, -0.95, 0.3), 0},
                                {"nonlinear, + 0.05 tanh(x)",
                                 ModelFixedPoint::spread(30, -0.9, 0.3), 0.05}};
  if (rank() == 0)
    std::cout << std::left << std::setw(34) << "problem (n = 30)"
              << std::setw(18) << "constant 0.5" << std::setw(10) << "aitken"
              << "iqn_ils\n";
  for (const Case& c : cases)
  {
    const ModelFixedPoint model(MPI_COMM_WORLD, c.lambda, c.beta);
    const Outcome constant = solve(model, parameters("constant", 0.5));
    const Outcome aitken = solve(model, parameters("aitken"));
    const Outcome iqn = solve(model, parameters("iqn_ils"));
    if (rank() == 0)
      std::cout << std::setw(34) << c.name << std::setw(18)
                << constant.iterations << std::setw(10) << aitken.iterations
                << iqn.iterations << "\n";
    // |x - x*| <= |(I - J)^-1| |r| with |(I - J)^-1| < 1 / (1 - 0.35).
    const std::int64_t n = model.num_nodes();
    const std::vector<double> reference =
        c.beta == 0 ? model.affine_fixed_point() : iqn.x;
    EXPECT_LT(rms_difference(constant.x, reference, n), 2e-10) << c.name;
    EXPECT_LT(rms_difference(aitken.x, reference, n), 2e-10) << c.name;
    EXPECT_LT(rms_difference(iqn.x, reference, n), 2e-10) << c.name;
    EXPECT_LT(iqn.iterations, aitken.iterations) << c.name;
    EXPECT_LT(aitken.iterations, constant.iterations) << c.name;
  }
}

TEST(CouplingFixedPoint, IqnIlsNeedsAtMostNPlusOneUpdatesOnAnAffineMap)
{
  for (int n : {6, 12, 24})
  {
    // Distinct eigenvalues: the Krylov space fills all n dimensions.
    const ModelFixedPoint model(MPI_COMM_WORLD,
                                ModelFixedPoint::spread(n, -0.95, 0.5));
    CouplingParameters p = parameters("iqn_ils");
    p.tolerance = 1e-9;
    const Outcome run = solve(model, p);
    if (rank() == 0)
      std::cout << "IQN-ILS, n = " << n << ": " << run.iterations - 1
                << " updates (" << run.iterations << " evaluations)\n";
    EXPECT_LE(run.iterations - 1, n + 1) << "n = " << n;
    EXPECT_LT(
        rms_difference(run.x, model.affine_fixed_point(), model.num_nodes()),
        1e-8);
  }
}

TEST(CouplingFixedPoint, AitkenConvergesWherePlainIterationDiverges)
{
  // Added mass beyond 1: x <- S(F(x)) amplifies the lowest mode by 1.4.
  const ModelFixedPoint model(MPI_COMM_WORLD,
                              ModelFixedPoint::added_mass(30, 1.4));
  CouplingParameters plain = parameters("constant", 1.0);
  plain.max_iterations = 60;
  std::vector<double> x(model.local_size(), 0.0);
  CouplingLoop loop(MPI_COMM_WORLD, plain, model.num_nodes());
  try
  {
    loop.solve(1, x, [&model](auto x, auto y) { model.apply(x, y); });
    FAIL() << "plain iteration converged";
  }
  catch (const CouplingNotConverged& e)
  {
    EXPECT_GT(e.residuals().back(), 1e3 * e.residuals().front());
  }
  const Outcome aitken = solve(model, parameters("aitken"));
  const Outcome iqn = solve(model, parameters("iqn_ils"));
  if (rank() == 0)
    std::cout << "rho = 1.4: plain diverges, aitken " << aitken.iterations
              << ", iqn_ils " << iqn.iterations << " iterations\n";
  EXPECT_LT(
      rms_difference(aitken.x, model.affine_fixed_point(), model.num_nodes()),
      1e-9);
  EXPECT_LT(
      rms_difference(iqn.x, model.affine_fixed_point(), model.num_nodes()),
      1e-9);
}

TEST(CouplingFixedPoint, MaxIterationsThrowsWithStepAndHistory)
{
  const ModelFixedPoint model(MPI_COMM_WORLD,
                              ModelFixedPoint::added_mass(30, 0.9));
  CouplingParameters p = parameters("aitken");
  p.max_iterations = 3;
  CouplingLoop loop(MPI_COMM_WORLD, p, model.num_nodes());
  std::vector<double> x(model.local_size(), 0.0);
  try
  {
    loop.solve(7, x, [&model](auto x, auto y) { model.apply(x, y); });
    FAIL() << "no exception";
  }
  catch (const CouplingNotConverged& e)
  {
    EXPECT_EQ(e.step(), 7);
    EXPECT_EQ(e.residuals().size(), 3u);
    EXPECT_EQ(std::string(e.what()).rfind(
                  "coupling step 7: not converged in 3 sub-iterations, "
                  "|r|/sqrt(N) = ",
                  0),
              0u)
        << e.what();
  }
}

TEST(CouplingFixedPoint, SolverFailureAfterGrowingResidualIsDivergence)
{
  // Plain iteration on an added-mass ratio of 1.4 grows the residual; the
  // "solid" then fails on the wild iterate, as a real Newton would, and
  // on every halving of the update after it.
  const ModelFixedPoint model(MPI_COMM_WORLD,
                              ModelFixedPoint::added_mass(30, 1.4));
  int calls = 0;
  auto failing_at = [&](int failing_call)
  {
    return [&, failing_call](auto x, auto y)
    {
      if (++calls >= failing_call)
        throw std::runtime_error("solid step 1: Newton did not converge");
      model.apply(x, y);
    };
  };
  {
    CouplingLoop loop(MPI_COMM_WORLD, parameters("constant", 1.0),
                      model.num_nodes());
    std::vector<double> x(model.local_size(), 0.0);
    calls = 0;
    try
    {
      loop.solve(3, x, failing_at(6));
      FAIL() << "no exception";
    }
    catch (const CouplingNotConverged& e)
    {
      EXPECT_EQ(e.step(), 3);
      ASSERT_EQ(e.residuals().size(), 5u);
      EXPECT_GT(e.residuals().back(), e.residuals().front());
      const std::string what = e.what();
      EXPECT_EQ(
          what.rfind("coupling step 3 diverged: the interface residual", 0), 0u)
          << what;
      EXPECT_NE(what.find("sub-iteration 12 failed (also with its update "
                          "halved 6 times): solid step 1: Newton did "
                          "not converge"),
                std::string::npos)
          << what;
      EXPECT_EQ(calls, 12); // 5 evaluations, the failure and 6 halvings
    }
  }
  {
    // A failure in the first sub-iteration is the solver's own: it passes
    // through unchanged.
    CouplingLoop loop(MPI_COMM_WORLD, parameters("constant", 1.0),
                      model.num_nodes());
    std::vector<double> x(model.local_size(), 0.0);
    calls = 0;
    EXPECT_THROW(
        {
          try
          {
            loop.solve(3, x, failing_at(1));
          }
          catch (const CouplingNotConverged&)
          {
            FAIL() << "reported as coupling divergence";
          }
        },
        std::runtime_error);
  }
}

TEST(CouplingFixedPoint, SolverFailureOnAWildUpdateHalvesIt)
{
  // A light wall: an added-mass ratio of 30, where the first relaxed
  // iterate (omega 0.1) overshoots the fixed point 3 times. The "solid"
  // fails on iterates farther than 2 |x*| from zero, as the real wall's
  // Newton does under a load many times the step's. The loop halves such
  // updates and reaches the fixed point the unhindered loop reaches.
  const ModelFixedPoint model(MPI_COMM_WORLD,
                              ModelFixedPoint::added_mass(30, 30));
  const std::vector<double> fixed_point = model.affine_fixed_point();
  const std::int64_t n = model.num_nodes();
  const std::vector<double> zero(fixed_point.size(), 0.0);
  const double bound = 2 * rms_difference(fixed_point, zero, n);
  for (const std::string method : {"iqn_ils", "aitken"})
  {
    CouplingParameters p = parameters(method);
    CouplingLoop loop(MPI_COMM_WORLD, p, n);
    std::vector<double> x(model.local_size(), 0.0);
    int failures = 0;
    const CouplingSummary s = loop.solve(
        1, x,
        [&](auto xk, auto y)
        {
          std::vector<double> v(xk.begin(), xk.end());
          if (rms_difference(v, zero, n) > bound)
          {
            ++failures;
            throw anxfsi::ElementInversion("solid step 1: inverted element");
          }
          model.apply(xk, y);
        });
    if (method == "iqn_ils") // Aitken's path happens to stay in bounds
    {
      EXPECT_GT(failures, 0);
    }
    EXPECT_EQ(s.halvings, failures) << method;
    EXPECT_EQ(int(s.history.size()) + failures, s.iterations) << method;
    EXPECT_LT(rms_difference(x, fixed_point, n), 1e-9) << method;
    if (rank() == 0)
      std::cout << method << ": " << s.iterations << " sub-iterations, "
                << failures << " halved updates\n";
  }
}

TEST(CouplingFixedPoint, NonFiniteResidualThrowsAtOnceOnEveryRank)
{
  const ModelFixedPoint model(MPI_COMM_WORLD,
                              ModelFixedPoint::added_mass(30, 0.9));
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()})
  {
    CouplingLoop loop(MPI_COMM_WORLD, parameters("iqn_ils"), model.num_nodes());
    std::vector<double> x(model.local_size(), 0.0);
    int calls = 0;
    // Only rank 0 blows up: the others must still throw, not hang.
    auto blow_up = [&](auto x, auto y)
    {
      model.apply(x, y);
      if (++calls == 2 && rank() == 0 && !y.empty())
        y[0] = bad;
    };
    try
    {
      loop.solve(4, x, blow_up);
      FAIL() << "no exception";
    }
    catch (const CouplingResidualNotFinite& e)
    {
      EXPECT_EQ(calls, 2);
      EXPECT_EQ(e.residuals().size(), 2u);
      const std::string expected =
          std::string("coupling step 4, sub-iteration 2: interface residual "
                      "|r|/sqrt(N) is ") +
          (std::isnan(bad) ? "nan" : "inf") +
          " (S(F(x)) returned non-finite values)";
      EXPECT_EQ(e.what(), expected);
    }
  }
}

TEST(CouplingFixedPoint, IqnIlsReuseAndExactRestart)
{
  // Five "time steps" with a new load each: reusing past columns pays off,
  // and a loop read back from a checkpoint written after step 2 continues
  // exactly. (36 unknowns: whole nodes on each of 1 or 2 ranks.)
  ModelFixedPoint model(MPI_COMM_WORLD, ModelFixedPoint::added_mass(36, 0.95));
  auto apply = [&model](auto x, auto y) { model.apply(x, y); };
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const auto file = std::filesystem::temp_directory_path() /
                    ("anxfsi_iqn_restart_np" + std::to_string(size) + ".h5");
  const std::vector<std::int64_t> nodes = model.local_nodes();
  std::map<int, std::vector<int>> iterations;
  std::vector<double> final_x;
  for (int reuse : {0, 2})
  {
    CouplingParameters p = parameters("iqn_ils");
    p.iqn_reuse = reuse;
    CouplingLoop loop(MPI_COMM_WORLD, p, model.num_nodes());
    std::vector<double> x(model.local_size(), 0.0);
    std::vector<double> x_checkpoint;
    for (int step = 1; step <= 5; ++step)
    {
      model.set_load(step);
      iterations[reuse].push_back(loop.solve(step, x, apply).iterations);
      if (step == 2 && reuse == 2)
      {
        anxfsi::checkpoint::Writer w(MPI_COMM_WORLD, file, "iqn");
        loop.write_checkpoint(w, "coupling/", nodes);
        w.commit();
        x_checkpoint = x;
      }
    }
    if (reuse == 2)
    {
      anxfsi::checkpoint::Reader in(MPI_COMM_WORLD, file);
      // Another method does not take the history.
      CouplingLoop aitken(MPI_COMM_WORLD, parameters("aitken"),
                          model.num_nodes());
      EXPECT_FALSE(aitken.read_checkpoint(in, "coupling/", nodes));
      CouplingLoop restarted(MPI_COMM_WORLD, p, model.num_nodes());
      ASSERT_TRUE(restarted.read_checkpoint(in, "coupling/", nodes));
      for (int step = 3; step <= 5; ++step)
      {
        model.set_load(step);
        EXPECT_EQ(restarted.solve(step, x_checkpoint, apply).iterations,
                  iterations[reuse][step - 1]);
      }
      EXPECT_EQ(x_checkpoint, x) << "restart is not exact";
    }
  }
  if (rank() == 0)
  {
    std::filesystem::remove(file);
    std::cout << "IQN-ILS iterations per step, reuse 0 / 2:";
    for (int s = 0; s < 5; ++s)
      std::cout << " " << iterations[0][s] << "/" << iterations[2][s];
    std::cout << "\n";
  }
  EXPECT_LT(iterations[2][4], iterations[0][4]);
}

namespace
{
/// The local part of a global vector split as ModelFixedPoint splits it.
std::vector<double> local_part(const std::vector<double>& global)
{
  int r = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::size_t n = global.size();
  return {global.begin() + n * r / size, global.begin() + n * (r + 1) / size};
}

/// A deterministic global vector of n entries, different per seed.
std::vector<double> pattern(std::size_t n, int seed)
{
  std::vector<double> v(n);
  for (std::size_t j = 0; j < n; ++j)
    v[j] = std::sin(0.7 * (j + 1) * (seed + 1) + seed);
  return v;
}
} // namespace

TEST(CouplingFixedPoint, IqnIlsColumnCapDropsOldestFirst)
{
  // No filter, so only the cap removes columns: step 1 adds 5 (6 updates),
  // of which the cap keeps 4; step 2 adds 2, which push out the 2 oldest
  // of step 1.
  const ModelFixedPoint model(MPI_COMM_WORLD,
                              ModelFixedPoint::added_mass(30, 0.95));
  IqnIls iqn(MPI_COMM_WORLD, 0.1, 1, 0.0, 4);
  std::vector<double> x(model.local_size(), 0.0), y(x.size()), r(x.size());
  auto updates = [&](int count)
  {
    for (int k = 0; k < count; ++k)
    {
      model.apply(x, y);
      for (std::size_t j = 0; j < x.size(); ++j)
        r[j] = y[j] - x[j];
      x = iqn.next(x, r);
      EXPECT_LE(iqn.columns(), 4);
      EXPECT_LE(iqn.info().columns, 4);
    }
  };
  iqn.start_step();
  updates(6);
  EXPECT_EQ(iqn.columns_per_step(), (std::vector<int>{4}));
  iqn.start_step();
  updates(3);
  EXPECT_EQ(iqn.columns_per_step(), (std::vector<int>{2, 2}));
  updates(3);
  EXPECT_EQ(iqn.columns_per_step(), (std::vector<int>{4, 0}));
  EXPECT_EQ(iqn.info().columns, 4);
}

TEST(CouplingFixedPoint, IqnIlsWarnsOnIllConditionedColumns)
{
  const std::size_t n = 30;
  const std::vector<double> x(local_part(std::vector<double>(n, 0.0)));
  const std::vector<double> u = pattern(n, 0), v = pattern(n, 1),
                            w = pattern(n, 2);
  // Residuals r0 = u, r1 = u + v, r2 = r1 + v + eps w: the columns
  // r1 - r0 = v and r2 - r1 = v + eps w are independent to eps only.
  auto third_warning = [&](double eps)
  {
    IqnIls iqn(MPI_COMM_WORLD, 0.1, 0, 0.0, 100);
    iqn.start_step();
    std::vector<double> r = u;
    for (int k = 0; k < 3; ++k)
    {
      iqn.next(x, local_part(r));
      if (k < 2)
      {
        EXPECT_EQ(iqn.info().warning, "") << "k = " << k;
      }
      for (std::size_t j = 0; j < n; ++j)
        r[j] += v[j] + (k == 1 ? eps * w[j] : 0.0);
    }
    return iqn.info().warning;
  };
  const std::string near = third_warning(1e-11), well = third_warning(1.0);
  if (rank() == 0)
    std::cout << "eps 1e-11: \"" << near << "\"\n";
  EXPECT_NE(near.find("ill-conditioned"), std::string::npos) << near;
  EXPECT_NE(near.find("coupling.iqn_filter"), std::string::npos) << near;
  EXPECT_EQ(well, "");

  // Independent columns up to half the 30 unknowns: the 15th warns, once
  // per step.
  IqnIls iqn(MPI_COMM_WORLD, 0.1, 1, 0.0, 100);
  iqn.start_step();
  std::vector<double> r = u;
  std::vector<std::string> warnings;
  for (int k = 0; k < 17; ++k)
  {
    iqn.next(x, local_part(r));
    warnings.push_back(iqn.info().warning);
    // Unit vectors, slightly mixed: well-conditioned columns.
    const std::vector<double> d = pattern(n, 3 + k);
    for (std::size_t j = 0; j < n; ++j)
      r[j] += (int(j) == 2 * k % 29 ? 1.0 : 0.0) + 0.1 * d[j];
  }
  for (int k = 0; k < 17; ++k)
    EXPECT_EQ(warnings[k].empty(), k != 15)
        << "k = " << k << ": " << warnings[k];
  EXPECT_NE(warnings[15].find("15 least-squares columns for 30 interface "
                              "unknowns"),
            std::string::npos)
      << warnings[15];
  iqn.start_step(); // a new step may warn again
  iqn.next(x, local_part(r));
  EXPECT_NE(iqn.info().warning, "");
}

TEST(CouplingFixedPoint, PredictorsAndParameterChecks)
{
  const std::vector<double> d_n{1, 2, 3}, d_nm1{0, 1, 5};
  EXPECT_EQ(predict_displacement(Predictor::linear, d_n, d_nm1),
            (std::vector<double>{2, 3, 1}));
  EXPECT_EQ(predict_displacement(Predictor::constant, d_n, d_nm1), d_n);
  EXPECT_EQ(predict_displacement(Predictor::linear, d_n, {}), d_n);
  EXPECT_EQ(coupling_method("iqn_ils"), CouplingMethod::iqn_ils);
  EXPECT_STREQ(to_string(CouplingMethod::aitken), "aitken");
  EXPECT_THROW(coupling_method("newton"), std::runtime_error);
  CouplingParameters p;
  EXPECT_NO_THROW(p.validate());
  p.iqn_max_columns = 0;
  EXPECT_THROW(
      {
        try
        {
          p.validate();
        }
        catch (const std::runtime_error& e)
        {
          EXPECT_EQ(
              std::string(e.what()).rfind("[coupling] iqn_max_columns:", 0),
              0u);
          throw;
        }
      },
      std::runtime_error);
  p = {};
  p.omega = 1.5;
  EXPECT_THROW(p.validate(), std::runtime_error);
}

TEST(CouplingFixedPoint, RanksWithoutInterfaceDofsTakePart)
{
  // The whole interface vector on rank 0, none elsewhere (as for ranks
  // whose part of the solid does not touch Γ_FSI): every method must still
  // converge on every rank, to the same answer as in serial.
  std::optional<ModelFixedPoint> model;
  if (rank() == 0)
    model.emplace(MPI_COMM_SELF, ModelFixedPoint::added_mass(30, 0.95));
  auto apply = [&model](auto x, auto y)
  {
    if (model)
      model->apply(x, y);
  };
  for (const std::string method : {"constant", "aitken", "iqn_ils"})
  {
    CouplingParameters p = parameters(method, 0.5);
    p.iqn_reuse = 1;
    CouplingLoop loop(MPI_COMM_WORLD, p, 10);
    std::vector<double> x(model ? model->local_size() : 0, 0.0);
    for (int step = 1; step <= 2; ++step)
    {
      // Every rank must have seen the same residuals (a skipped reduction
      // on the empty rank pairs collectives wrongly without hanging).
      const CouplingSummary s = loop.solve(step, x, apply);
      double mine[2] = {double(s.iterations), s.residual}, lo[2], hi[2];
      MPI_Allreduce(mine, lo, 2, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
      MPI_Allreduce(mine, hi, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
      EXPECT_EQ(lo[0], hi[0]) << method << " step " << step;
      EXPECT_EQ(lo[1], hi[1]) << method << " step " << step;
    }
    if (model)
    {
      const std::vector<double> exact = model->affine_fixed_point();
      double worst = 0;
      for (std::size_t j = 0; j < x.size(); ++j)
        worst = std::max(worst, std::abs(x[j] - exact[j]));
      EXPECT_LT(worst, 1e-9) << method;
    }
  }
}

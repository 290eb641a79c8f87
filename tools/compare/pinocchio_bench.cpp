// Times Pinocchio's crba, computeCoriolisMatrix, computeGeneralizedGravity, rnea and the partial
// derivatives of rnea and aba (computeRNEADerivatives, computeABADerivatives) on the robot
// and states that tools/compare/pinocchio.py writes, and prints the results at the first state
// so the script can check that this model is the one it verified.
//
// Input (whitespace-separated numbers, written by pinocchio.py):
//   gx gy gz  n
//   per joint: R (3x3, row-major) p (3) of the joint placement in its parent joint's frame,
//              mass, centre of mass (3), inertia about the centre of mass (3x3, row-major)
//   count, then count states: q (n) qd (n) qdd (n)
// Output: "check <name> v..." lines, then "time <name> <median ns> <min ns>" lines.
//
// Two timing protocols: by default (the hot set) each sample is about 2 ms of calls cycling
// through the states, 200 samples; with a second argument `passes P` (the large set), each
// sample is one pass over every state in order, P samples per function, so that a set larger
// than the caches and the branch predictors' memory is timed as it is.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

namespace pin = pinocchio;
using Vec = Eigen::VectorXd;

static volatile double sink;

// Median and minimum over `samples` of the mean time per call of `f`, cycling through the states
// (the same protocol as the Criterion benches: many calls per sample, median of the samples).
template <class F>
static std::pair<double, double> time_it(F f, int count) {
  using clk = std::chrono::steady_clock;
  int k = 0;
  // Calibrate the number of calls per sample to about 2 ms.
  long reps = 1;
  for (;;) {
    auto t0 = clk::now();
    for (long r = 0; r < reps; ++r) { f(k); k = (k + 1) % count; }
    double dt = std::chrono::duration<double>(clk::now() - t0).count();
    if (dt > 2e-3) break;
    reps *= 2;
  }
  std::vector<double> per_call;
  for (int s = 0; s < 200; ++s) {
    auto t0 = clk::now();
    for (long r = 0; r < reps; ++r) { f(k); k = (k + 1) % count; }
    double dt = std::chrono::duration<double, std::nano>(clk::now() - t0).count();
    per_call.push_back(dt / reps);
  }
  std::sort(per_call.begin(), per_call.end());
  return {per_call[per_call.size() / 2], per_call.front()};
}

// Median and minimum over `passes` samples of the mean time per call of one pass over all
// `count` states.
template <class F>
static std::pair<double, double> time_passes(F f, int count, int passes) {
  using clk = std::chrono::steady_clock;
  std::vector<double> per_call;
  for (int s = 0; s < passes; ++s) {
    auto t0 = clk::now();
    for (int k = 0; k < count; ++k) f(k);
    double dt = std::chrono::duration<double, std::nano>(clk::now() - t0).count();
    per_call.push_back(dt / count);
  }
  std::sort(per_call.begin(), per_call.end());
  return {per_call[per_call.size() / 2], per_call.front()};
}

static void print_vec(const char* name, const Eigen::MatrixXd& m) {
  std::printf("check %s", name);
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) std::printf(" %.17g", m(i, j));
  std::printf("\n");
}

int main(int argc, char** argv) {
  int passes = 0;
  if (argc == 4 && std::string(argv[2]) == "passes") passes = std::atoi(argv[3]);
  if (!(argc == 2 || passes > 0)) {
    std::fprintf(stderr, "usage: %s MODEL_AND_STATES.txt [passes P]\n", argv[0]);
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", argv[1]);
    return 2;
  }
  double gx, gy, gz;
  int n;
  in >> gx >> gy >> gz >> n;
  pin::Model model;
  model.gravity.linear() << gx, gy, gz;
  pin::JointIndex parent = 0;
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix3d R, I;
    Eigen::Vector3d p, c;
    double m;
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) in >> R(r, s);
    in >> p(0) >> p(1) >> p(2) >> m >> c(0) >> c(1) >> c(2);
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) in >> I(r, s);
    parent = model.addJoint(parent, pin::JointModelRZ(), pin::SE3(R, p), "j" + std::to_string(i));
    model.appendBodyToJoint(parent, pin::Inertia(m, c, I), pin::SE3::Identity());
  }
  int count;
  in >> count;
  std::vector<Vec> q(count, Vec(n)), qd(count, Vec(n)), qdd(count, Vec(n));
  for (int k = 0; k < count; ++k) {
    for (int i = 0; i < n; ++i) in >> q[k](i);
    for (int i = 0; i < n; ++i) in >> qd[k](i);
    for (int i = 0; i < n; ++i) in >> qdd[k](i);
  }
  if (!in) {
    std::fprintf(stderr, "%s: truncated input\n", argv[1]);
    return 2;
  }
  pin::Data data(model);

  pin::crba(model, data, q[0]);
  data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
  print_vec("B", data.M);
  print_vec("C", pin::computeCoriolisMatrix(model, data, q[0], qd[0]));
  print_vec("g", pin::computeGeneralizedGravity(model, data, q[0]));
  print_vec("tau", pin::rnea(model, data, q[0], qd[0], qdd[0]));
  pin::computeRNEADerivatives(model, data, q[0], qd[0], qdd[0]);
  print_vec("dtau_dq", data.dtau_dq);
  print_vec("dtau_dqd", data.dtau_dv);

  auto report = [](const char* name, std::pair<double, double> t) {
    std::printf("time %s %.2f %.2f\n", name, t.first, t.second);
  };
  auto time_it = [&](auto f, int count) {
    return passes > 0 ? time_passes(f, count, passes) : ::time_it(f, count);
  };
  report("crba", time_it([&](int k) { pin::crba(model, data, q[k]); sink = data.M(0, 0); }, count));
  report("computeCoriolisMatrix", time_it([&](int k) {
    sink = pin::computeCoriolisMatrix(model, data, q[k], qd[k])(0, 0); }, count));
  report("computeGeneralizedGravity", time_it([&](int k) {
    sink = pin::computeGeneralizedGravity(model, data, q[k])(0); }, count));
  report("rnea", time_it([&](int k) { sink = pin::rnea(model, data, q[k], qd[k], qdd[k])(0); }, count));
  // Both fill data.M too (computeABADerivatives its inverse): the partial derivatives of tau
  // and of qdd with respect to q, qd and qdd or tau.
  report("computeRNEADerivatives", time_it([&](int k) {
    pin::computeRNEADerivatives(model, data, q[k], qd[k], qdd[k]);
    sink = data.dtau_dq(0, 0); }, count));
  // At each state's rnea torque, precomputed, so that only the derivatives are timed.
  std::vector<Vec> tau(count);
  for (int k = 0; k < count; ++k) tau[k] = pin::rnea(model, data, q[k], qd[k], qdd[k]);
  report("computeABADerivatives", time_it([&](int k) {
    pin::computeABADerivatives(model, data, q[k], qd[k], tau[k]);
    sink = data.ddq_dq(0, 0); }, count));
  report("crba+coriolis+gravity", time_it([&](int k) {
    pin::crba(model, data, q[k]);
    double s = data.M(0, 0);
    s += pin::computeCoriolisMatrix(model, data, q[k], qd[k])(0, 0);
    s += pin::computeGeneralizedGravity(model, data, q[k])(0);
    sink = s; }, count));
  return 0;
}

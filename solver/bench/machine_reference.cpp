#include "machine_reference.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include <Eigen/Dense>

namespace hqp::bench {

namespace {

template <class F>
double medianMicroseconds(F&& f, int repeat, double max_seconds, int& samples) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(repeat));
  const auto stop = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(max_seconds));
  for (int r = 0; r < repeat && (r < 10 || Clock::now() < stop); ++r) {
    const auto t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  samples = static_cast<int>(t.size());
  return t[t.size() / 2];
}

}  // namespace

DenseReference denseReference(const Problem& p, int repeat, double max_seconds) {
  DenseReference ref;
  int rows = 0;
  for (const auto& L : p.levels) rows += L.rows();
  Eigen::MatrixXd J(rows, p.n);
  int r = 0;
  for (const auto& L : p.levels) {
    J.middleRows(r, L.rows()) = L.A;
    r += L.rows();
  }
  ref.rows = rows;
  ref.cols = p.n;
  const Eigen::MatrixXd Jt = J.transpose();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Jt.rows(), Jt.cols());
  volatile double sink = 0;  // the factors are read, so that the work cannot be optimised away
  ref.householder_qr_us = medianMicroseconds([&] { qr.compute(Jt); sink = qr.matrixQR()(0, 0); }, repeat,
                                             max_seconds, ref.samples);
  if (rows == p.n) {
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(p.n);
    int lu_samples = 0;
    ref.partial_piv_lu_us = medianMicroseconds([&] { lu.compute(J); sink = lu.matrixLU()(0, 0); }, repeat,
                                               max_seconds, lu_samples);
  }
  return ref;
}

}  // namespace hqp::bench

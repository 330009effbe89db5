#include "machine_reference.hpp"

#include <algorithm>
#include <chrono>

namespace hqp::bench {

namespace {

using Clock = std::chrono::steady_clock;

Clock::time_point deadline(double max_seconds) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(max_seconds));
}

double microsecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class F>
double medianMicroseconds(F&& f, int repeat, double max_seconds, int& samples) {
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(repeat));
  const auto stop = deadline(max_seconds);
  for (int r = 0; r < repeat && (r < 10 || Clock::now() < stop); ++r) {
    const auto t0 = Clock::now();
    f();
    t.push_back(microsecondsSince(t0));
  }
  samples = static_cast<int>(t.size());
  return medianOf(std::move(t));
}

Eigen::MatrixXd stackedRows(const Problem& p) {
  int rows = 0;
  for (const auto& L : p.levels) rows += L.rows();
  Eigen::MatrixXd J(rows, p.n);
  int r = 0;
  for (const auto& L : p.levels) {
    J.middleRows(r, L.rows()) = L.A;
    r += L.rows();
  }
  return J;
}

}  // namespace

DenseFactorisations::DenseFactorisations(const Problem& p)
    : J_(stackedRows(p)), Jt_(J_.transpose()), qr_(Jt_.rows(), Jt_.cols()), lu_(square() ? J_.rows() : 0) {}

void DenseFactorisations::householderQr() {
  qr_.compute(Jt_);
  sink_ = qr_.matrixQR()(0, 0);
}

void DenseFactorisations::partialPivLu() {
  if (!square()) return;
  lu_.compute(J_);
  sink_ = lu_.matrixLU()(0, 0);
}

DenseReference denseReference(const Problem& p, int repeat, double max_seconds) {
  DenseFactorisations f(p);
  DenseReference ref;
  ref.rows = f.rows();
  ref.cols = f.cols();
  ref.householder_qr_us = medianMicroseconds([&] { f.householderQr(); }, repeat, max_seconds, ref.samples);
  if (f.square()) {
    int lu_samples = 0;
    ref.partial_piv_lu_us = medianMicroseconds([&] { f.partialPivLu(); }, repeat, max_seconds, lu_samples);
  }
  return ref;
}

std::vector<std::vector<double>> interleavedMicroseconds(const std::vector<std::function<void()>>& calls, int rounds,
                                                         double max_seconds) {
  for (int r = 0; r < 10; ++r)
    for (const auto& call : calls) call();
  std::vector<std::vector<double>> t(calls.size());
  for (auto& v : t) v.reserve(static_cast<std::size_t>(std::max(rounds, 10)));
  const auto stop = deadline(max_seconds);
  for (int r = 0; r < std::max(rounds, 10) && (r < 10 || Clock::now() < stop); ++r)
    for (std::size_t i = 0; i < calls.size(); ++i) {
      const auto t0 = Clock::now();
      calls[i]();
      t[i].push_back(microsecondsSince(t0));
    }
  return t;
}

double medianRatio(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> q(a.size());
  for (std::size_t r = 0; r < a.size(); ++r) q[r] = a[r] / b[r];
  return medianOf(std::move(q));
}

}  // namespace hqp::bench

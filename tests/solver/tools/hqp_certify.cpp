// hqp-certify: checks the HCOD solver on the problems of a file against
// references that do not trust it: the cascade solved from scratch at each
// level (compared by the spec's rule) and the lexicographic KKT certificate
// of tests/solver/support (kkt_certificate.hpp) applied to every answer.
// Where they disagree it prints the conditioning of the rows held above the
// last level, which tells a rank decision (a nearly dependent set of held
// rows) from a search that stopped short.
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hqp/baselines.hpp"
#include "hqp/hcod_solver.hpp"
#include "hqp/hlsp_json.hpp"
#include "kkt_certificate.hpp"

namespace {

using namespace hqp;
using namespace hqp::test;

const char* kUsage =
    "usage: hqp-certify [options] FILE\n"
    "\n"
    "Solves every problem of FILE (an hlsp/1 problem or a JSON Lines trajectory) with\n"
    "  cold   HcodSolver, time_warm_start = false\n"
    "  warm   HcodSolver, time_warm_start = true, along the file in order\n"
    "  ref    CascadeSolver (the cascade solved from scratch at each level)\n"
    "and checks each answer with the lexicographic KKT certificate (per-level\n"
    "stationarity with sign-constrained multipliers of the higher levels' held rows,\n"
    "relative residual <= 1e-6), and cold and warm against ref by the spec's rule\n"
    "(every row's violation within 1e-6 (1 + |bounds|)).\n"
    "\n"
    "Prints one line per problem where a check fails or ref is not optimal:\n"
    "  step, ref status, cold / warm vs ref (= or DIFF), KKT worst relative residual\n"
    "  of ref / cold / warm, then, at cold's point, the rows that the certificate\n"
    "  holds above the last level (equalities, violated rows, rows at a bound within\n"
    "  1e-7 (1 + |bound|)): their count, smallest / largest singular value, the\n"
    "  smallest pivot of their QR in priority order without pivoting (what the\n"
    "  HCOD's rank test sees), |u_cold - u_ref| and its part along the right\n"
    "  singular vector of that smallest singular value, then |u_warm - u_ref|;\n"
    "  a note when a failed certificate is inconclusive (its\n"
    "  multiplier search stopped at its cap).\n"
    "Then a summary line.\n"
    "\n"
    "Options:\n"
    "  --from N   check from problem N on (0-based; earlier ones still warm-start)\n"
    "  --to N     stop before problem N\n"
    "  --all      print every problem, not only those with a failure\n"
    "  --help     this text\n"
    "\n"
    "Exit status: 0 when every HCOD answer (cold and warm) is optimal, passes the\n"
    "certificate and equals ref's; 1 otherwise (ref's own failures are printed and\n"
    "counted, and an HCOD answer that differs from a failed ref counts as a difference);\n"
    "2 on bad usage or input.\n";

struct HeldConditioning {
  int rows = 0;
  double sigma_ratio = 0;  ///< smallest / largest singular value
  double min_pivot = 0;    ///< smallest |R_ii| of the QR of the held rows (as columns), priority order
  double du_weak = 0;      ///< |v^T du|, v the right singular vector of the smallest singular value above
};

HeldConditioning heldConditioning(const Problem& p, const Eigen::VectorXd& u, const Eigen::VectorXd& du) {
  HeldConditioning c;
  const std::vector<HeldRow> held = heldRows(p, u, static_cast<int>(p.levels.size()) - 1);
  c.rows = static_cast<int>(held.size());
  if (c.rows == 0) return c;
  Eigen::MatrixXd H(c.rows, p.n);
  for (int r = 0; r < c.rows; ++r) H.row(r) = p.levels[held[r].level].A.row(held[r].row);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(H, Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  const Eigen::Index rank_slots = std::min<Eigen::Index>(c.rows, p.n);
  c.sigma_ratio = s[0] > 0 ? s[rank_slots - 1] / s[0] : 0.0;
  c.du_weak = std::abs(svd.matrixV().col(rank_slots - 1).dot(du));
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(H.transpose());
  c.min_pivot = qr.matrixQR().diagonal().head(rank_slots).cwiseAbs().minCoeff();
  return c;
}

int parseCount(const char* flag, const char* value) {
  char* end = nullptr;
  const long v = value ? std::strtol(value, &end, 10) : -1;
  if (value == nullptr || *end != '\0' || v < 0) {
    std::fprintf(stderr, "hqp-certify: %s needs a non-negative integer, got '%s'\n", flag, value ? value : "");
    std::exit(2);
  }
  return static_cast<int>(v);
}

}  // namespace

int main(int argc, char** argv) {
  std::string file;
  int from = 0, to = -1;
  bool all = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--from") {
      from = parseCount("--from", i + 1 < argc ? argv[++i] : nullptr);
    } else if (a == "--to") {
      to = parseCount("--to", i + 1 < argc ? argv[++i] : nullptr);
    } else if (a == "--all") {
      all = true;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "hqp-certify: unknown option %s (see --help)\n", a.c_str());
      return 2;
    } else if (file.empty()) {
      file = a;
    } else {
      std::fprintf(stderr, "hqp-certify: one FILE only (got %s and %s)\n", file.c_str(), a.c_str());
      return 2;
    }
  }
  if (file.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::vector<ProblemEntry> entries;
  std::string io_error;
  if (!readProblemFile(file, entries, io_error)) {
    std::fprintf(stderr, "hqp-certify: %s\n", io_error.c_str());
    return 2;
  }
  for (const ProblemEntry& e : entries) {
    if (!e.ok()) {
      std::fprintf(stderr, "hqp-certify: %s, problem at line %d: %s\n", file.c_str(), e.line, e.error->message.c_str());
      return 2;
    }
  }
  const int end = to < 0 ? static_cast<int>(entries.size()) : std::min(to, static_cast<int>(entries.size()));
  // An empty range checked nothing and still printed "0 problems: ... 0" with exit 0.
  if (from >= end) {
    std::fprintf(stderr, "hqp-certify: %s: no problem in --from %d .. %s (the file has %zu)\n", file.c_str(), from,
                 to < 0 ? "the end" : ("--to " + std::to_string(to)).c_str(), entries.size());
    return 2;
  }
  std::printf("hqp-certify: %s, problems %d..%d of %zu\n", file.c_str(), from, end - 1, entries.size());

  SolverOptions cold_options;
  cold_options.time_warm_start = false;
  HcodSolver cold(cold_options), warm;
  CascadeSolver reference;
  int checked = 0, ref_not_optimal = 0, cold_diff = 0, warm_diff = 0;
  int kkt_fail_ref = 0, kkt_fail_cold = 0, kkt_fail_warm = 0, not_optimal = 0;
  for (int i = 0; i < end; ++i) {
    const Problem& p = entries[i].problem;
    const Result rw = warm.solve(p);
    if (i < from) continue;
    ++checked;
    const Result rc = cold.solve(p);
    const Result rr = reference.solve(p);
    const bool ref_ok = rr.status == Status::Optimal;
    const bool hcod_ok = rc.status == Status::Optimal && rw.status == Status::Optimal;
    const ViolationComparison vc = compareViolations(p, rr.w, rc.w);
    const ViolationComparison vw = compareViolations(p, rr.w, rw.w);
    const KktReport kr = checkKkt(p, rr.u), kc = checkKkt(p, rc.u), kw = checkKkt(p, rw.u);
    ref_not_optimal += !ref_ok;
    not_optimal += !hcod_ok;
    cold_diff += !vc.agree;
    warm_diff += !vw.agree;
    kkt_fail_ref += !kr.pass;
    kkt_fail_cold += !kc.pass;
    kkt_fail_warm += !kw.pass;
    const bool failure = !ref_ok || !hcod_ok || !vc.agree || !vw.agree || !kr.pass || !kc.pass || !kw.pass;
    if (!failure && !all) continue;
    auto inconclusive = [](const KktReport& k) {
      for (const KktLevelReport& l : k.levels)
        if (!l.pass && !l.converged) return true;
      return false;
    };
    const Eigen::VectorXd du = rc.u - rr.u;
    const HeldConditioning h = heldConditioning(p, rc.u, du);
    std::printf(
        "%5d ref %-14s cold %-4s warm %-4s kkt ref/cold/warm %.1e/%.1e/%.1e | held %d, sigma min/max %.1e, "
        "min pivot %.1e | |du| %.2e, weak part %.2e | warm |du| %.2e%s%s\n",
        i, toString(rr.status), vc.agree ? "=" : "DIFF", vw.agree ? "=" : "DIFF", kr.worst, kc.worst, kw.worst, h.rows,
        h.sigma_ratio, h.min_pivot, du.norm(), h.du_weak, (rw.u - rr.u).norm(),
        hcod_ok ? "" : (std::string(" (hcod cold ") + toString(rc.status) + ", warm " + toString(rw.status) + ")").c_str(),
        inconclusive(kr) || inconclusive(kc) || inconclusive(kw) ? " (a failed certificate is inconclusive: its multiplier search hit its cap)" : "");
  }
  std::printf(
      "%d problems: ref not optimal %d; differ from ref: cold %d, warm %d; KKT failures: ref %d, cold %d, warm %d; "
      "HCOD not optimal %d\n",
      checked, ref_not_optimal, cold_diff, warm_diff, kkt_fail_ref, kkt_fail_cold, kkt_fail_warm, not_optimal);
  const bool pass = cold_diff + warm_diff + kkt_fail_cold + kkt_fail_warm + not_optimal == 0;
  return pass ? 0 : 1;
}

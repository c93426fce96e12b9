// Two-class semidefinite bound with triangle cuts through CSDP's `csdp` program (sdp_bound.hpp).
//
// Debian ships CSDP as the program only (coinor-csdp; no library package), so the problem is
// written in SDPA sparse format to a private temporary folder and `csdp` runs as a child process.
// Nothing it returns is trusted: the bound is recomputed from its dual vector (certify).

#include "sdp_bound.hpp"

#include "tipforge/core/executable.hpp"

#include <Eigen/Eigenvalues>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

extern char** environ;

namespace tipforge::cluster_detail {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A valid inequality Σ coefficient · X_ab ≥ rhs of the K-partition relaxation, over `members`
// (ascending). Types: 0 = clique, Σ_{a<b ∈ Q} X_ab ≥ −K/2 over |Q| = K + 1 areas (for K = 2 the
// triangle (+, +, +)); 1, 2, 3 = triangle X_ij + X_jk + X_ik with two signs flipped ≥ −1, i.e.
// (+, −, −), (−, +, −), (−, −, +) over i < j < k; 4 = pair X_ij ≥ −1/(K − 1) (K ≥ 3).
struct Cut {
  std::vector<int> members;
  int type = 0;
  bool operator<(const Cut& o) const { return std::tie(members, type) < std::tie(o.members, o.type); }
};

constexpr double signs[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};

struct Term {
  int a, b;
  double coefficient;
};

// The terms of a cut (pairs a < b) and its right-hand side, for K classes.
std::vector<Term> cut_terms(const Cut& c, int k, double& rhs) {
  std::vector<Term> terms;
  const std::vector<int>& v = c.members;
  if (c.type == 4) {
    rhs = -1.0 / (k - 1);
    terms.push_back({v[0], v[1], 1.0});
  } else if (c.type == 0) {
    rhs = -0.5 * k;
    for (std::size_t p = 0; p < v.size(); ++p)
      for (std::size_t q = p + 1; q < v.size(); ++q) terms.push_back({v[p], v[q], 1.0});
  } else {
    rhs = -1.0;
    const int pairs[3][2] = {{v[0], v[1]}, {v[1], v[2]}, {v[0], v[2]}};
    for (int e = 0; e < 3; ++e) terms.push_back({pairs[e][0], pairs[e][1], signs[c.type][e]});
  }
  return terms;
}

// Removes the folder and its files when the bound is done.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "tipforge-sdp-XXXXXX").string();
    if (mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// SDPA sparse format: max tr(C X) s.t. tr(A_i X) = a_i; block 1 is X (N × N), block 2 the cuts'
// slacks (diagonal), so cut p reads Σ coefficient · X − slack_p = rhs_p. C_ij = −(K − 1)/(2K) S_ij.
bool write_problem(const std::string& file, const Eigen::MatrixXd& s, int k, const std::vector<Cut>& cuts) {
  const int n = static_cast<int>(s.rows());
  std::ofstream out(file);
  out.precision(17);
  out << n + static_cast<int>(cuts.size()) << '\n' << (cuts.empty() ? 1 : 2) << '\n' << n;
  if (!cuts.empty()) out << ' ' << -static_cast<int>(cuts.size());
  out << '\n';
  std::vector<std::vector<Term>> terms(cuts.size());
  std::vector<double> rhs(cuts.size(), 0.0);
  for (std::size_t p = 0; p < cuts.size(); ++p) terms[p] = cut_terms(cuts[p], k, rhs[p]);
  for (int i = 0; i < n; ++i) out << "1 ";
  for (double r : rhs) out << r << ' ';
  out << '\n';
  const double scale = -0.5 * (k - 1) / k;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (s(i, j) != 0.0) out << "0 1 " << i + 1 << ' ' << j + 1 << ' ' << scale * s(i, j) << '\n';
  for (int i = 0; i < n; ++i) out << i + 1 << " 1 " << i + 1 << ' ' << i + 1 << " 1\n";
  for (std::size_t p = 0; p < cuts.size(); ++p) {
    for (const Term& e : terms[p])
      out << n + p + 1 << " 1 " << e.a + 1 << ' ' << e.b + 1 << ' ' << 0.5 * e.coefficient << '\n';
    out << n + p + 1 << " 2 " << p + 1 << ' ' << p + 1 << " -1\n";
  }
  return static_cast<bool>(out);
}

// Runs `csdp problem solution` in `dir`, output discarded, one OpenMP thread; stops it at the
// deadline. True when it exited (any status: the solution file is judged by certify).
bool run_csdp(const std::string& csdp, const std::string& dir, Clock::time_point deadline, bool timed) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  // csdp reads an optional param.csdp from its working folder: run it in the private one.
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  std::vector<std::string> env_strings{"OMP_NUM_THREADS=1"};
  for (char** e = environ; *e != nullptr; ++e)
    if (std::string(*e).rfind("OMP_NUM_THREADS=", 0) != 0) env_strings.emplace_back(*e);
  std::vector<char*> env;
  env.reserve(env_strings.size() + 1);
  for (std::string& e : env_strings) env.push_back(e.data());
  env.push_back(nullptr);
  std::string program = csdp, problem = "problem.dat-s", solution = "problem.sol";
  char* argv[] = {program.data(), problem.data(), solution.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, csdp.c_str(), &actions, nullptr, argv, env.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return false;
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) return WIFEXITED(status);
    if (done < 0) return false;
    if (timed && Clock::now() >= deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// CSDP's solution file: the dual vector y on the first line, then "matrix block i j value" lines
// (matrix 1 = Z, 2 = X; upper triangle). Fills y (m values) and X's block 1.
bool read_solution(const std::string& file, int m, Eigen::MatrixXd& x, std::vector<double>& y) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return false;
  std::istringstream first(line);
  y.assign(static_cast<std::size_t>(m), 0.0);
  for (double& v : y)
    if (!(first >> v)) return false;
  x.setZero();
  int matrix = 0, block = 0, i = 0, j = 0;
  double v = 0.0;
  while (in >> matrix >> block >> i >> j >> v) {
    if (matrix != 2 || block != 1 || i < 1 || j < 1 || i > x.rows() || j > x.rows()) continue;
    x(i - 1, j - 1) = x(j - 1, i - 1) = v;
  }
  return true;
}

// The certified bound of the dual vector y (see sdp_bound.hpp): half objective ≥ Σ_{i<j} S / K −
// (Σ y_i − Σ w_p rhs_p + N λ_max(M)), w_p = max(0, −y_{N+p}).
double certify(const Eigen::MatrixXd& s, int k, const std::vector<Cut>& cuts, const std::vector<double>& y) {
  const auto n = s.rows();
  Eigen::MatrixXd m = (-0.5 * (k - 1) / k) * s;
  m.diagonal().setZero();
  double dual = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    m(i, i) -= y[static_cast<std::size_t>(i)];
    dual += y[static_cast<std::size_t>(i)];
  }
  for (std::size_t p = 0; p < cuts.size(); ++p) {
    const double w = std::max(0.0, -y[static_cast<std::size_t>(n) + p]);
    if (w == 0.0) continue;
    double rhs = 0.0;
    for (const Term& e : cut_terms(cuts[p], k, rhs)) {
      m(e.a, e.b) += 0.5 * w * e.coefficient;
      m(e.b, e.a) += 0.5 * w * e.coefficient;
    }
    dual -= w * rhs;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m, Eigen::EigenvaluesOnly);
  // The eigenvalue's rounding error is far below this margin (a relative 1e-12 of M's size).
  const double lambda_max = eig.eigenvalues().maxCoeff() + 1e-12 * m.cwiseAbs().maxCoeff() * static_cast<double>(n);
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) total += s(i, j);
  return total / k - (dual + static_cast<double>(n) * lambda_max);
}

using Violated = std::vector<std::pair<double, Cut>>;

// Every triangle inequality violated at X (types 0 … 3 for K = 2; 1 … 3, the only valid ones, for
// K ≥ 3), as (violation, cut).
void violated_triangles(const Eigen::MatrixXd& x, int k, Violated& out) {
  const int n = static_cast<int>(x.rows());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int l = j + 1; l < n; ++l)
        for (int t = k == 2 ? 0 : 1; t < 4; ++t) {
          const double lhs = signs[t][0] * x(i, j) + signs[t][1] * x(j, l) + signs[t][2] * x(i, l);
          if (lhs < -1.0 - 1e-6) out.push_back({-1.0 - lhs, {{i, j, l}, t}});
        }
}

// K ≥ 3: the pairs below −1/(K − 1), and the clique inequalities found greedily: from each area,
// add the area of least Σ X to the members so far until K + 1 are chosen.
void violated_pairs_and_cliques(const Eigen::MatrixXd& x, int k, Violated& out) {
  const int n = static_cast<int>(x.rows());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (x(i, j) < -1.0 / (k - 1) - 1e-6) out.push_back({-1.0 / (k - 1) - x(i, j), {{i, j}, 4}});
  if (n < k + 1) return;
  for (int start = 0; start < n; ++start) {
    std::vector<int> q{start};
    Eigen::VectorXd sum = x.col(start);
    double lhs = 0.0;
    while (static_cast<int>(q.size()) < k + 1) {
      int best = -1;
      for (int j = 0; j < n; ++j)
        if (std::find(q.begin(), q.end(), j) == q.end() && (best < 0 || sum(j) < sum(best))) best = j;
      lhs += sum(best);
      sum += x.col(best);
      q.push_back(best);
    }
    if (lhs < -0.5 * k - 1e-6) {
      std::sort(q.begin(), q.end());
      out.push_back({-0.5 * k - lhs, {q, 0}});
    }
  }
}

// Appends the `count` most violated inequalities at X not in `cuts` yet; false when none is
// violated by more than 1e-6.
bool separate(const Eigen::MatrixXd& x, int k, int count, std::vector<Cut>& cuts) {
  const std::set<Cut> have(cuts.begin(), cuts.end());
  Violated found;
  violated_triangles(x, k, found);
  if (k >= 3) violated_pairs_and_cliques(x, k, found);
  Violated violated;
  for (auto& f : found)
    if (have.count(f.second) == 0) violated.push_back(std::move(f));
  std::sort(violated.begin(), violated.end(), [](const auto& a, const auto& b) {
    return a.second < b.second || (!(b.second < a.second) && a.first > b.first);
  });
  violated.erase(
      std::unique(violated.begin(), violated.end(),
                  [](const auto& a, const auto& b) { return !(a.second < b.second) && !(b.second < a.second); }),
      violated.end());
  if (violated.empty()) return false;
  const auto keep = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, count)), violated.size());
  std::partial_sort(
      violated.begin(), violated.begin() + static_cast<std::ptrdiff_t>(keep), violated.end(),
      [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  for (std::size_t v = 0; v < keep; ++v) cuts.push_back(violated[v].second);
  return true;
}

// Removes the cuts whose multiplier w_p is below 1e-6 of the largest: they do not hold the bound,
// and each cut costs a row and column of CSDP's dense Schur complement.
void drop_inactive(int n, const std::vector<double>& y, std::vector<Cut>& cuts) {
  double largest = 0.0;
  for (std::size_t p = 0; p < cuts.size(); ++p) largest = std::max(largest, -y[static_cast<std::size_t>(n) + p]);
  std::vector<Cut> kept;
  for (std::size_t p = 0; p < cuts.size(); ++p)
    if (-y[static_cast<std::size_t>(n) + p] > 1e-6 * largest) kept.push_back(std::move(cuts[p]));
  cuts = std::move(kept);
}

}  // namespace

std::string find_csdp() {
  return find_executable("csdp").string();
}

SdpBoundResult partition_sdp_bound(const Eigen::MatrixXd& s, int k, const SdpBoundLimits& limits) {
  SdpBoundResult result;
  const std::string csdp = find_csdp();
  if (csdp.empty()) {
    result.note = "csdp not found on PATH (Debian package coinor-csdp)";
    return result;
  }
  const TempDir dir;
  if (dir.path().empty()) {
    result.note = "could not create a temporary folder";
    return result;
  }
  const bool timed = limits.time_limit_s > 0.0;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(std::max(0.0, limits.time_limit_s)));
  const int n = static_cast<int>(s.rows());
  std::vector<Cut> cuts;
  Eigen::MatrixXd x(n, n);
  std::vector<double> y;
  const std::string problem = (fs::path(dir.path()) / "problem.dat-s").string();
  const std::string solution = (fs::path(dir.path()) / "problem.sol").string();
  for (int round = 0; round < limits.rounds; ++round) {
    std::error_code ec;
    fs::remove(solution, ec);
    if (!write_problem(problem, s, k, cuts)) {
      result.note = "could not write the SDP problem";
      break;
    }
    const int m = n + static_cast<int>(cuts.size());
    if (!run_csdp(csdp, dir.path(), deadline, timed) || !read_solution(solution, m, x, y)) {
      result.note = timed && Clock::now() >= deadline ? "time limit" : "csdp gave no solution";
      break;
    }
    const double bound = certify(s, k, cuts, y);
    if (!result.ran || bound > result.half_lower_bound) result.half_lower_bound = bound;
    result.ran = true;
    result.rounds = round + 1;
    result.cuts = static_cast<int>(cuts.size());
    if (round + 1 >= limits.rounds || result.half_lower_bound >= limits.stop_at_half) break;
    drop_inactive(n, y, cuts);
    if (!separate(x, k, limits.cuts_per_area * n, cuts)) break;
  }
  return result;
}

}  // namespace tipforge::cluster_detail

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

// A triangle inequality s_ij X_ij + s_jk X_jk + s_ik X_ik ≥ −1 over i < j < k with an even number of
// minus signs: type 0 = (+, +, +), 1 = (+, −, −), 2 = (−, +, −), 3 = (−, −, +).
struct Cut {
  int i, j, k, type;
  bool operator<(const Cut& o) const { return std::tie(i, j, k, type) < std::tie(o.i, o.j, o.k, o.type); }
};

constexpr double signs[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};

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
// slacks (diagonal), so cut p reads Σ s X − slack_p = −1.
bool write_problem(const std::string& file, const Eigen::MatrixXd& s, const std::vector<Cut>& cuts) {
  const int n = static_cast<int>(s.rows());
  std::ofstream out(file);
  out.precision(17);
  out << n + static_cast<int>(cuts.size()) << '\n' << (cuts.empty() ? 1 : 2) << '\n' << n;
  if (!cuts.empty()) out << ' ' << -static_cast<int>(cuts.size());
  out << '\n';
  for (int i = 0; i < n; ++i) out << "1 ";
  for (std::size_t p = 0; p < cuts.size(); ++p) out << "-1 ";
  out << '\n';
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (s(i, j) != 0.0) out << "0 1 " << i + 1 << ' ' << j + 1 << ' ' << -0.25 * s(i, j) << '\n';
  for (int i = 0; i < n; ++i) out << i + 1 << " 1 " << i + 1 << ' ' << i + 1 << " 1\n";
  for (std::size_t p = 0; p < cuts.size(); ++p) {
    const Cut& c = cuts[p];
    const int a[3][2] = {{c.i, c.j}, {c.j, c.k}, {c.i, c.k}};
    for (int e = 0; e < 3; ++e)
      out << n + p + 1 << " 1 " << a[e][0] + 1 << ' ' << a[e][1] + 1 << ' ' << 0.5 * signs[c.type][e] << '\n';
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

// The certified bound of the dual vector y (see sdp_bound.hpp): half objective ≥ ½ Σ_{i<j} S −
// (Σ y_i + Σ w_p + N λ_max(M)), w_p = max(0, −y_{N+p}).
double certify(const Eigen::MatrixXd& s, const std::vector<Cut>& cuts, const std::vector<double>& y) {
  const auto n = s.rows();
  Eigen::MatrixXd m = -0.25 * s;
  m.diagonal().setZero();
  double dual = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    m(i, i) -= y[static_cast<std::size_t>(i)];
    dual += y[static_cast<std::size_t>(i)];
  }
  for (std::size_t p = 0; p < cuts.size(); ++p) {
    const double w = std::max(0.0, -y[static_cast<std::size_t>(n) + p]);
    if (w == 0.0) continue;
    dual += w;
    const Cut& c = cuts[p];
    const int a[3][2] = {{c.i, c.j}, {c.j, c.k}, {c.i, c.k}};
    for (int e = 0; e < 3; ++e) {
      m(a[e][0], a[e][1]) += 0.5 * w * signs[c.type][e];
      m(a[e][1], a[e][0]) += 0.5 * w * signs[c.type][e];
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m, Eigen::EigenvaluesOnly);
  // The eigenvalue's rounding error is far below this margin (a relative 1e-12 of M's size).
  const double lambda_max = eig.eigenvalues().maxCoeff() + 1e-12 * m.cwiseAbs().maxCoeff() * static_cast<double>(n);
  double half_total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) half_total += 0.5 * s(i, j);
  return half_total - (dual + static_cast<double>(n) * lambda_max);
}

// Appends the `count` most violated triangle inequalities at X not in `cuts` yet; false when none is
// violated by more than 1e-6.
bool separate(const Eigen::MatrixXd& x, int count, std::vector<Cut>& cuts) {
  const std::set<Cut> have(cuts.begin(), cuts.end());
  std::vector<std::pair<double, Cut>> violated;
  const int n = static_cast<int>(x.rows());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k)
        for (int t = 0; t < 4; ++t) {
          const double lhs = signs[t][0] * x(i, j) + signs[t][1] * x(j, k) + signs[t][2] * x(i, k);
          if (lhs < -1.0 - 1e-6 && have.count({i, j, k, t}) == 0) violated.push_back({lhs, {i, j, k, t}});
        }
  if (violated.empty()) return false;
  const auto keep = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, count)), violated.size());
  std::partial_sort(
      violated.begin(), violated.begin() + static_cast<std::ptrdiff_t>(keep), violated.end(),
      [](const auto& a, const auto& b) { return a.first < b.first || (a.first == b.first && a.second < b.second); });
  for (std::size_t v = 0; v < keep; ++v) cuts.push_back(violated[v].second);
  return true;
}

}  // namespace

std::string find_csdp() {
  return find_executable("csdp").string();
}

SdpBoundResult two_class_sdp_bound(const Eigen::MatrixXd& s, const SdpBoundLimits& limits) {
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
    if (!write_problem(problem, s, cuts)) {
      result.note = "could not write the SDP problem";
      break;
    }
    const int m = n + static_cast<int>(cuts.size());
    if (!run_csdp(csdp, dir.path(), deadline, timed) || !read_solution(solution, m, x, y)) {
      result.note = timed && Clock::now() >= deadline ? "time limit" : "csdp gave no solution";
      break;
    }
    const double bound = certify(s, cuts, y);
    if (!result.ran || bound > result.half_lower_bound) result.half_lower_bound = bound;
    result.ran = true;
    result.rounds = round + 1;
    result.cuts = static_cast<int>(cuts.size());
    if (round + 1 < limits.rounds && !separate(x, limits.cuts_per_area * n, cuts)) break;
  }
  return result;
}

}  // namespace tipforge::cluster_detail

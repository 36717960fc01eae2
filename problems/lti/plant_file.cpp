// A plant from a TOML file (docs/lti.md, "Plant files"): a transfer function, zeros/poles/gain
// or a single-input single-output state space, each with a delay, converted to the transfer
// function the loop is built on. Every error names the file, the line and the key.
#include <Eigen/Eigenvalues>
#include <toml++/toml.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "problems/lti/model.hpp"

namespace gaintune::lti {
namespace {

/// Errors as "FILE:LINE: key 'K': ...".
struct Reader {
  std::string file;
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& msg) const {
    const std::string line = n && n->source().begin.line ? ":" + std::to_string(n->source().begin.line) : "";
    throw InputError(file + line + ": key '" + key + "': " + msg);
  }
  double number(const toml::node* n, const std::string& key) const {
    if (!n || !(n->is_floating_point() || n->is_integer())) fail(n, key, "expected a number");
    const double v = n->value<double>().value();
    if (!std::isfinite(v)) fail(n, key, "expected a finite number");
    return v;
  }
  std::vector<double> numbers(const toml::node* n, const std::string& key) const {
    const auto* a = n ? n->as_array() : nullptr;
    if (!a || a->empty()) fail(n, key, "expected a non-empty list of numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) out.push_back(number(a->get(i), key + "[" + std::to_string(i) + "]"));
    return out;
  }
  Eigen::MatrixXd matrix(const toml::node* n, const std::string& key) const {
    const auto* a = n ? n->as_array() : nullptr;
    if (!a || a->empty()) fail(n, key, "expected a matrix: a list of rows, each a list of numbers");
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < a->size(); ++i) rows.push_back(numbers(a->get(i), key + "[" + std::to_string(i) + "]"));
    for (const auto& row : rows)
      if (row.size() != rows[0].size()) fail(n, key, "rows of different lengths (" + std::to_string(rows[0].size()) + " and " + std::to_string(row.size()) + ")");
    Eigen::MatrixXd m(static_cast<long>(rows.size()), static_cast<long>(rows[0].size()));
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (std::size_t j = 0; j < rows[0].size(); ++j) m(static_cast<long>(i), static_cast<long>(j)) = rows[i][j];
    return m;
  }
  /// [re, im] pairs; a complex one (im != 0) stands for its conjugate pair.
  Polynomial roots_polynomial(const toml::node* n, const std::string& key) const {
    const auto* a = n ? n->as_array() : nullptr;
    if (!a) fail(n, key, "expected a list of [re, im] pairs");
    Polynomial p{1.0};
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string at = key + "[" + std::to_string(i) + "]";
      const auto pair = numbers(a->get(i), at);
      if (pair.size() != 2) fail(a->get(i), at, "expected [re, im]");
      p = pair[1] == 0.0 ? multiply(p, {1.0, -pair[0]}) : multiply(p, {1.0, -2.0 * pair[0], pair[0] * pair[0] + pair[1] * pair[1]});
    }
    return p;
  }
};

/// The characteristic polynomial det(sI - M) by Faddeev-LeVerrier (exact for small integer matrices).
Polynomial characteristic(const Eigen::MatrixXd& M) {
  const long n = M.rows();
  Polynomial c(static_cast<std::size_t>(n + 1));
  c[0] = 1.0;
  Eigen::MatrixXd Mk = Eigen::MatrixXd::Identity(n, n), AM;
  for (long k = 1; k <= n; ++k) {
    AM = M * Mk;
    c[static_cast<std::size_t>(k)] = -AM.trace() / static_cast<double>(k);
    Mk = AM + c[static_cast<std::size_t>(k)] * Eigen::MatrixXd::Identity(n, n);
  }
  return c;
}

}  // namespace

PlantFile load_plant_file(const std::string& path, const std::string& what) {
  Reader r{quote_path(path)};
  std::error_code ec;
  if (path.empty() || !std::filesystem::is_regular_file(path, ec))
    throw InputError(what + ": plant: " + r.file + " is not a regular file (a TOML plant file; docs/lti.md)");
  if (std::filesystem::file_size(path, ec) > (std::size_t{1} << 20)) throw InputError(what + ": plant: " + r.file + " is larger than 1 MiB");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (!in && !in.eof()) throw InputError(what + ": plant: " + r.file + " could not be read");
  const std::string text = buffer.str();
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(r.file + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  const std::set<std::string> tf{"num", "den"}, zpk{"zeros", "poles", "gain"}, ss{"A", "B", "C", "D"};
  std::set<std::string> given;
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    if (!tf.count(key) && !zpk.count(key) && !ss.count(key) && key != "delay" && key != "description")
      r.fail(&v, key, "unknown (allowed: num, den | zeros, poles, gain | A, B, C, D; and delay, description)");
    if (key != "delay" && key != "description") given.insert(key);
  }
  auto is_form = [&](const std::set<std::string>& form) {
    return !given.empty() && std::all_of(given.begin(), given.end(), [&](const std::string& k) { return form.count(k) > 0; });
  };
  const double delay = root.get("delay") ? r.number(root.get("delay"), "delay") : 0.0;
  if (delay < 0.0) r.fail(root.get("delay"), "delay", "must be >= 0");
  const std::string where = what + ": plant " + r.file;
  if (is_form(tf)) {
    for (const char* k : {"num", "den"})
      if (!root.get(k)) r.fail(nullptr, k, "missing (a transfer function has num and den)");
    PlantFile out;
    out.tf = make_transfer_function(r.numbers(root.get("num"), "num"), r.numbers(root.get("den"), "den"), delay, where);
    return out;
  }
  if (is_form(zpk)) {
    for (const char* k : {"zeros", "poles", "gain"})
      if (!root.get(k)) r.fail(nullptr, k, "missing (zeros, poles and gain; zeros = [] for none)");
    const double k = r.number(root.get("gain"), "gain");
    if (k == 0.0) r.fail(root.get("gain"), "gain", "must not be 0");
    Polynomial num = r.roots_polynomial(root.get("zeros"), "zeros");
    for (double& c : num) c *= k;
    PlantFile out;
    out.tf = make_transfer_function(num, r.roots_polynomial(root.get("poles"), "poles"), delay, where);
    return out;
  }
  if (is_form(ss)) {
    for (const char* k : {"A", "B", "C"})
      if (!root.get(k)) r.fail(nullptr, k, "missing (a state space has A, B, C and optionally D)");
    const Eigen::MatrixXd A = r.matrix(root.get("A"), "A"), B = r.matrix(root.get("B"), "B"), C = r.matrix(root.get("C"), "C");
    const long n = A.rows();
    if (A.cols() != n) r.fail(root.get("A"), "A", "must be square (" + std::to_string(n) + " x " + std::to_string(A.cols()) + ")");
    if (B.rows() != n) r.fail(root.get("B"), "B", std::to_string(B.rows()) + " rows for " + std::to_string(n) + " states");
    if (C.cols() != n) r.fail(root.get("C"), "C", std::to_string(C.cols()) + " columns for " + std::to_string(n) + " states");
    const bool mimo = B.cols() == 2 && C.rows() == 2;
    if (!mimo && (B.cols() != 1 || C.rows() != 1))
      r.fail(B.cols() != 1 ? root.get("B") : root.get("C"), B.cols() != 1 ? "B" : "C",
             "a " + std::to_string(C.rows()) + " x " + std::to_string(B.cols()) +
                 " plant; one input and one output, or two and two (a 2 x 2 MIMO plant), are supported");
    if (n > 8) r.fail(root.get("A"), "A", std::to_string(n) + " states; at most 8");
    double feedthrough = 0.0;  // SISO: D, the biproper part
    if (root.get("D")) {
      const Eigen::MatrixXd D = r.matrix(root.get("D"), "D");
      if (D.rows() != C.rows() || D.cols() != B.cols())
        r.fail(root.get("D"), "D", "must be " + std::to_string(C.rows()) + " x " + std::to_string(B.cols()) + " (outputs x inputs)");
      if (mimo && D.cwiseAbs().maxCoeff() != 0.0)
        r.fail(root.get("D"), "D", "direct feedthrough (D != 0) of a 2 x 2 plant is not supported: it must be strictly proper");
      feedthrough = D(0, 0);
    }
    {  // an A badly scaled is refused before its characteristic polynomial cancels into nonsense
      const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
      check_roots_scaling(std::vector<cplx>(eig.data(), eig.data() + eig.size()), where, "eigenvalue of A");
    }
    if (mimo) {
      PlantFile out;
      out.is_mimo = true;
      out.mimo = MimoStateSpace{A, B, C, delay, root.get("description") && root.get("description")->is_string()
                                                    ? std::string(*root.get("description")->value<std::string>())
                                                    : std::string()};
      if (!std::isfinite(delay)) r.fail(root.get("delay"), "delay", "must be finite");
      return out;
    }
    // SISO: C adj(sI - A) B = det(sI - A + B C) - det(sI - A) (the matrix determinant lemma).
    const Polynomial den = characteristic(A), both = characteristic(A - B * C);
    Polynomial num(den.size());
    double scale = 0.0;
    for (std::size_t i = 0; i < den.size(); ++i) num[i] = both[i] - den[i], scale = std::max(scale, std::abs(num[i]));
    std::size_t lead = 0;  // cancelled leading terms (rounding leaves them at ~1e-16 of the rest)
    while (lead + 1 < num.size() && std::abs(num[lead]) <= 1e-12 * scale) ++lead;
    num.erase(num.begin(), num.begin() + static_cast<long>(lead));
    if (scale == 0.0 && feedthrough == 0.0) r.fail(root.get("C"), "C", "the plant's transfer function is 0 (C (sI - A)^-1 B = 0)");
    if (feedthrough != 0.0) {  // + D: num + D den
      Polynomial full(den.size(), 0.0);
      for (std::size_t i = 0; i < den.size(); ++i) full[i] = feedthrough * den[i];
      num = add(num, full);
    }
    PlantFile out;
    out.tf = make_transfer_function(num, den, delay, where);
    out.A = A, out.B = B.col(0), out.C = C.row(0), out.D = feedthrough;
    return out;
  }
  throw InputError(r.file + ": give exactly one form: num and den | zeros, poles and gain | A, B, C (and D); found " +
                   (given.empty() ? std::string("none") : join(std::vector<std::string>(given.begin(), given.end()))));
}

TransferFunction read_plant_file(const std::string& path, const std::string& what, StateSpace* state_space) {
  PlantFile f = load_plant_file(path, what);
  if (f.is_mimo)
    throw InputError(what + ": plant " + quote_path(path) + " is a 2 x 2 plant; this use takes one input and one output");
  if (state_space) *state_space = f.A.size() ? StateSpace{f.A, f.B, f.C, f.D} : StateSpace{};
  return f.tf;
}

}  // namespace gaintune::lti

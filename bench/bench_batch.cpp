// The C++ batch call alone, for bench/bench_python.py's "batch" figure (docs/performance.md, "The
// Python package"): the same points through Problem::evaluate_costs without the binding.
//
//   bench_batch SPEC POINTS.csv THREADS REPEATS
//
// POINTS.csv: one point per row, comma-separated. Prints the seconds of each repeat on one line.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/error.hpp"
#include "core/registry.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: bench_batch SPEC POINTS.csv THREADS REPEATS\n";
    return 2;
  }
  try {
    const auto problem = gaintune::ProblemRegistry::global().make(argv[1]);
    std::ifstream in(argv[2]);
    if (!in) throw gaintune::InputError(std::string("bench_batch: cannot read ") + argv[2]);
    std::vector<std::vector<double>> rows;
    for (std::string line; std::getline(in, line);) {
      if (line.empty()) continue;
      std::vector<double> row;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
      if (row.size() != problem->dimension()) throw gaintune::InputError("bench_batch: a row of the wrong dimension");
      rows.push_back(std::move(row));
    }
    Eigen::MatrixXd X(static_cast<long>(problem->dimension()), static_cast<long>(rows.size()));
    for (std::size_t j = 0; j < rows.size(); ++j)
      for (std::size_t i = 0; i < rows[j].size(); ++i) X(static_cast<long>(i), static_cast<long>(j)) = rows[j][i];
    std::vector<double> f(rows.size()), v(problem->constraint_count() ? rows.size() : 0);
    std::vector<unsigned char> done(rows.size());
    const gaintune::BatchControl control{.threads = std::stoi(argv[3])};
    const int repeats = std::stoi(argv[4]);
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      problem->evaluate_costs(X, f, v, done, control);
      std::cout << (r ? " " : "") << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    std::cout << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_batch: error: " << e.what() << "\n";
    return 2;
  }
}

#include "suites/point_report_io.hpp"

#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <fcntl.h>
#include <sys/prctl.h>
#include <dlfcn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>

#include "analysis/json.hpp"
#include "util/files.hpp"
#include "suites/run_driver.hpp"

#ifndef GAINTUNE_SOURCE_DIR
#define GAINTUNE_SOURCE_DIR "."
#endif
#ifndef GAINTUNE_PYTHON
#define GAINTUNE_PYTHON "/usr/bin/python3"
#endif

namespace gaintune::suites {

using nlohmann::json;
using analysis::format_number;
using analysis::json_number;

std::string analysis_dir() {
  const char* env = std::getenv("GAINTUNE_ANALYSIS_DIR");
  if (env && *env) return env;
  // An installed gaintune (cmake --install, any prefix): PREFIX/share/gaintune/analysis, found
  // from the file this code is in (bin/gaintune, or the Python module under lib/): relocatable.
  Dl_info info{};
  if (::dladdr(reinterpret_cast<const void*>(&analysis_dir), &info) && info.dli_fname) {
    std::error_code ec;
    std::filesystem::path dir = std::filesystem::canonical(info.dli_fname, ec).parent_path();
    for (int up = 0; !ec && up < 5 && !dir.empty(); ++up, dir = dir.parent_path()) {
      const auto candidate = dir / "share" / "gaintune" / "analysis";
      if (std::filesystem::is_regular_file(candidate / "plot_report.py", ec)) return candidate.string();
      if (dir == dir.root_path()) break;
    }
  }
  return std::string(GAINTUNE_SOURCE_DIR) + "/analysis";
}

void run_python(const std::vector<std::string>& args) {
  // fork + exec, no shell: the arguments pass as they are, and the child is tied to this
  // process (PR_SET_PDEATHSIG), so killing `gaintune report` stops its plot script too.
  std::vector<std::string> argv_s{GAINTUNE_PYTHON};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot start the plot script " + args.front() + " (fork failed)");
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before the prctl
    const int devnull = ::open("/dev/null", O_WRONLY);
    if (devnull >= 0) ::dup2(devnull, STDOUT_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("the plot script " + args.front() + " was lost (waitpid failed)");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("the plot script failed (" + args.front() + ", " +
                             (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                                : "signal " + std::to_string(WTERMSIG(status))) +
                             ")");
}

results::PointRecord point_record(const Problem& problem, std::span<const double> x, const PointReport& rep) {
  results::PointRecord p;
  p.status = rep.status;
  const auto names = problem.variable_names();
  for (std::size_t i = 0; i < x.size() && i < names.size(); ++i) p.variables.emplace_back(names[i], x[i]);
  for (const auto& q : rep.parameters) p.parameters.emplace_back(q.name, q.value);
  for (const auto& m : rep.metrics) p.metrics.emplace_back(m.name, m.value);
  return p;
}

nlohmann::json series_json(const TimeSeries& s, const std::vector<std::string>& channels) {
  std::vector<std::size_t> columns;
  for (const auto& c : channels) columns.push_back(s.channel(c));
  if (channels.empty())
    for (std::size_t c = 0; c < s.channels().size(); ++c) columns.push_back(c);
  nlohmann::json names = nlohmann::json::array(), rows = nlohmann::json::array();
  for (const auto c : columns) names.push_back(s.channels()[c]);
  for (std::size_t r = 0; r < s.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (const auto c : columns) row.push_back(analysis::json_number(s.at(r, c)));
    rows.push_back(std::move(row));
  }
  return {{"channels", std::move(names)}, {"rows", std::move(rows)}};
}

analysis::Table metrics_table(const std::vector<std::string>& labels, const std::vector<const PointReport*>& reports) {
  std::vector<std::string> header{"metric"};
  std::vector<bool> right{false};
  for (const auto& l : labels) header.push_back(l), right.push_back(true);
  header.push_back("meaning");
  right.push_back(false);
  analysis::Table t(header, right);
  std::vector<std::string> status{"status"};
  for (const auto* r : reports) status.push_back(r->status);
  status.push_back("");
  t.add_row(status);
  for (std::size_t i = 0; i < reports.front()->metrics.size(); ++i) {
    std::vector<std::string> row{reports.front()->metrics[i].name};
    for (const auto* r : reports) row.push_back(format_number(r->metrics[i].value, 8));
    row.push_back(reports.front()->metrics[i].help);
    t.add_row(row);
  }
  return t;
}

analysis::Table variables_table(const Problem& problem, const std::vector<std::string>& labels,
                                const std::vector<std::vector<double>>& points) {
  std::vector<std::string> header{"variable"};
  std::vector<bool> right{false};
  for (const auto& l : labels) header.push_back(l), right.push_back(true);
  header.insert(header.end(), {"lower", "upper"});
  right.insert(right.end(), {true, true});
  analysis::Table t(header, right);
  const auto names = problem.variable_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::vector<std::string> row{names[i]};
    for (const auto& x : points) row.push_back(format_number(x[i], 8));
    row.push_back(format_number(problem.bounds().lower[i]));
    row.push_back(format_number(problem.bounds().upper[i]));
    t.add_row(row);
  }
  return t;
}

results::ClosedLoopRecord closed_loop_record(const Problem& problem, std::span<const double> best, std::ostream& out) {
  const PointReporter& reporter = *problem.reporter();
  const auto refs = problem.reference_points();
  std::vector<PointReport> reports{reporter.report(best, 1, false)};
  std::vector<std::string> labels{"best"};
  std::vector<std::vector<double>> points{{best.begin(), best.end()}};
  for (const auto& r : refs) {
    reports.push_back(reporter.report(r.x, 1, false));
    labels.push_back(r.name);
    points.push_back(r.x);
  }
  std::vector<const PointReport*> ptrs;
  for (const auto& r : reports) ptrs.push_back(&r);
  out << variables_table(problem, labels, points).text() << "\n" << metrics_table(labels, ptrs).text();
  results::ClosedLoopRecord c{point_record(problem, best, reports[0]), {}};
  for (std::size_t i = 0; i < refs.size(); ++i)
    c.references.push_back({refs[i].name, refs[i].description, point_record(problem, refs[i].x, reports[i + 1])});
  return c;
}

std::vector<std::pair<std::string, std::filesystem::path>> draw_figures(const std::filesystem::path& dir,
                                                                       const std::vector<std::string>& labels,
                                                                       const std::vector<const PointReport*>& reports,
                                                                       const std::string& what) {
  if (reports.empty() || reports.front()->figures.empty()) return {};
  ensure_directory(dir, what);
  std::vector<std::pair<std::string, std::filesystem::path>> files;
  for (const auto& f : reports.front()->figures) files.emplace_back(f.name + ".png", dir / (f.name + ".png"));
  for (const auto& [name, path] : files) check_output_file(path, what);  // refused before the work
  // Everything is written into a private staging directory and then moved into `dir` file by
  // file (install_staged): the plot script never writes through a link or over a FIFO, and a
  // refused target leaves `dir` as it was. File names are built from indices, never from
  // labels (a label is data: it may be long or hold a '/').
  const auto staging = make_staging_directory(dir, what);
  try {
    json spec;
    spec["runs"] = json::array();
    for (std::size_t i = 0; i < reports.size(); ++i) {
      json series = json::object();
      for (std::size_t s = 0; s < reports[i]->series.size(); ++s) {
        const std::string csv = "run" + std::to_string(i) + "." + std::to_string(s) + ".csv";
        write_file_atomic(staging / csv, [&](std::ostream& os) { reports[i]->series[s].write_csv(os); }, what);
        series[reports[i]->series_names[s]] = csv;  // relative to figures.json
      }
      spec["runs"].push_back({{"label", labels[i]}, {"status", reports[i]->status}, {"series", series}});
    }
    spec["figures"] = json::array();
    for (const auto& f : reports.front()->figures) {
      json lines = json::array();
      for (const auto& l : f.lines) lines.push_back({{"x", l.x}, {"y", l.y}, {"right", l.right_axis}});
      spec["figures"].push_back({{"name", f.name}, {"title", f.title}, {"series", f.series}, {"lines", lines},
                                 {"xlabel", f.xlabel}, {"ylabel", f.ylabel}, {"equal_axes", f.equal_axes},
                                 {"log_x", f.log_x}});
    }
    write_file_atomic(staging / "figures.json", spec.dump(1) + "\n", what);
    run_python({analysis_dir() + "/plot_series.py", (staging / "figures.json").string(), staging.string()});
    install_staged(staging, dir, what);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(staging, ec);
    throw;
  }
  return files;
}

}  // namespace gaintune::suites

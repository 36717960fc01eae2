#pragma once
// COCO's data format for the bbob suite (docs/bbob.md, "COCO's data format"): the folder COCO's
// bbob logger writes ("bbob-new2": numbbo/coco-experiment, src/logger_bbob.c and the triggers of
// src/coco_observer.c), made from runs' recorded evaluations, so that COCO's post-processing
// (cocopp) reads gaintune's runs as it reads any COCO experiment's.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/convergence.hpp"

namespace gaintune::analysis {

/// One run on a bbob problem: its recorded evaluations in order (f, and x row-major when the
/// dimension is below 7) and COCO's optimal value (the problem's best_value).
struct CocoRun {
  int function = 0, instance = 0;
  std::size_t dimension = 0;
  double optimal_value = 0.0;
  std::uint64_t seed = 0;
  std::vector<double> f, x;
};

/// The rows COCO's bbob logger writes for one run, as text: .dat (the first evaluation, each
/// improvement that hits a new target, 20 per decade down to 1e-8, and the last), .tdat (at the
/// evaluations 1..10^(i/20) and D {1, 2, 5} 10^i, and the last), and the .info entry
/// "instance:evaluations|delta". Exposed for tests.
struct CocoRunText {
  std::string dat, tdat, info_entry;
};
CocoRunText coco_run_text(const CocoRun& run);

/// Writes COCO_DIR/ALGORITHM/ (bbobexp_fF.info, data_fF/bbobexp_fF_DIMD.{dat,tdat,rdat,mdat}) for
/// the runs of one algorithm, grouped by dimension and function and ordered by instance and
/// seed. `info` is the .info files' comment line; `version` their coco_version field.
/// Every file is written atomically; InputError for a folder that cannot be written.
void write_coco_bbob(const std::vector<CocoRun>& runs, const std::string& algorithm, const std::string& info,
                     const std::string& version, const std::filesystem::path& folder);

/// One run on a bbob-biobj problem: its recorded evaluations (two objectives each, and x
/// row-major up to 5 variables, what COCO's archive logs), the two bbob functions and instances
/// it pairs, COCO's ideal and nadir points and its reference hypervolume.
struct CocoBiobjRun {
  int function = 0, instance = 0;
  int first = 0, second = 0, first_instance = 0, second_instance = 0;
  std::size_t dimension = 0;
  double ideal[2]{}, nadir[2]{};
  double reference_hv = 0.0;
  std::uint64_t seed = 0;
  std::vector<double> y, x;
};

/// The rows COCO's bbob-biobj logger writes for one run (the hypervolume indicator "hyp"): .dat
/// (each archive update that hits a new target on HV_ref - HV + the distance to the region of
/// interest, and the last), .tdat (the evaluation triggers and the last), .rdat and .mdat
/// (headers: no restarts or recommendations), the .info entry and the final archive (.adat, in
/// the order of evaluation). Exposed for tests.
struct CocoBiobjText {
  std::string dat, tdat, rdat, mdat, info_entry, adat;
};
CocoBiobjText coco_biobj_run_text(const CocoBiobjRun& run);

/// The run's indicator as COCO's logger computes it after every evaluation, as a best-so-far
/// trace (cocopp's runtimes are read from these values).
RunTrace coco_biobj_indicator_trace(const CocoBiobjRun& run);

/// COCO's folder of a bbob-biobj function: its two functions' groups ("1-separable_2-moderate").
std::string coco_biobj_folder(int first, int second);

/// Writes COCO_DIR/ALGORITHM/ as COCO's bbob-biobj logger does (FOLDER_hyp.info, FOLDER/
/// bbob-biobj_fF_dD_hyp.{dat,tdat,rdat}, .mdat, archive/bbob-biobj_fF_iI_dD_nondom_final.adat)
/// for the runs of one algorithm. Every file is written atomically.
void write_coco_biobj(const std::vector<CocoBiobjRun>& runs, const std::string& algorithm, const std::string& info,
                      const std::string& version, const std::filesystem::path& folder);

}  // namespace gaintune::analysis

#pragma once
// A suite's campaign over realisations (issue 39): `fluidbed verify --seeds 1-5` runs every
// case at each particles.seed into OUT/seed-<s>/ (a one-seed suite folder each, with its own
// results.json, packing cache and shared pasts), and OUT/results.json holds one record per
// record name over the seeds: its realisations, the mean, the spread, the confidence interval
// of the mean deviation from theory and the verdict from it (ensemble.hpp: pass, fail, or
// undecided with the n that would decide it). Pure functions on results objects.
#include "fluidbed/verification/suites.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fluidbed::verification {

/// The most realisations one `--seeds` may ask for.
constexpr int max_seeds = 64;
/// The largest particles.seed (the scene key's range).
constexpr std::uint64_t max_seed_value = 4294967295ULL;

/// `--seeds TEXT`: a count "N" (seeds 1 to N), a range "A-B", a list "A,B,C", or lists of
/// ranges ("1-3,7"). Throws std::invalid_argument naming --seeds, the text and what is allowed
/// for an empty text or item, a reversed range, a non-numeric item, a repeated seed, a seed
/// above max_seed_value, or more than max_seeds seeds.
std::vector<std::uint64_t> parse_seeds(const std::string& text);

/// The folder of one realisation of a --seeds run: OUT/seed-<s>.
std::string seed_folder(std::uint64_t seed);

/// The ensemble records of one-seed results objects (each a `fluidbed verify` results.json,
/// one per seed, all of one suite), in the first one's record order (records of other seeds
/// not in it appended). Each record keeps the first realisation's static fields (name, case,
/// scenario, quantity, unit, error_kind, tolerance and reason, expected and its reason and
/// range) and gets: measured and theory, the means over the realisations that measured one;
/// "verdict" (pass, fail, undecided; "info" for records not scored); "pass" (verdict pass);
/// "error" (the mean deviation's magnitude, in the record's terms); "ensemble": {n, seeds,
/// measured, theory, passes, deviation: {mean, sd, half_width, interval}, measured_mean,
/// measured_sd, confidence, n_to_decide}. A record without a finite measured value at some
/// seed (a case that did not run, an outcome record) takes its verdict from the realisations'
/// own pass flags: pass where all pass, fail where all fail, else undecided (n_to_decide -1).
std::vector<nlohmann::json> ensemble_records(
    const std::vector<std::pair<std::uint64_t, nlohmann::json>>& per_seed,
    double confidence = 0.95);

/// One realisation of a suite run: its seed (none: the scenes' or --set's), its folder (OUT,
/// or OUT/seed-<s> with --seeds), the --set arguments of its cases and its task-name prefix.
struct Realisation {
  std::optional<std::uint64_t> seed;
  std::string out;
  std::vector<std::string> sets;
  std::string prefix;
  nlohmann::json earlier_campaign;  // the run that produced the folder's cases, kept by --rescore
};

/// How the tasks ended, by task name: the count that failed to run, their log tails and their
/// failure.json (outcome and message).
struct Ended {
  int failures_to_run = 0;
  std::map<std::string, std::string> errors;
  std::map<std::string, nlohmann::json> failures;
};

/// This invocation: its wall, its jobs, its executor's name, when it started.
struct Invocation {
  double wall_s = 0;
  int jobs = 0;
  std::string executor;
  std::string started_utc;
};


/// What the gathering of a campaign needs of its options.
struct CampaignOptions {
  std::string suite;
  std::string closure;              ///< empty: the scenes'
  std::vector<std::string> select;  ///< --only; empty: every case
  bool rescore = false, resume = false;
};

/// The campaign block of a results object: its own, or for an older results.json one built
/// from its wall when that covers its longest case (a rescore's wall is seconds); null when
/// neither says.
nlohmann::json campaign_of(const nlohmann::json& results);

/// --rescore and --resume: the folder must hold this suite's results, if any (else
/// std::invalid_argument naming the option, the folder and its suite); returns the campaign of
/// the run that produced them (null if none, or for a fresh run).
nlohmann::json earlier_campaign_in(const CampaignOptions& o, const std::filesystem::path& dir);

/// The campaign of a realisation's results: the wall of the run that produced its cases. A
/// rescore keeps the earlier run's; a resume adds its own wall to the earlier invocations'
/// (wall_complete false where an interrupted invocation wrote no results.json, so its wall is
/// not known); a fresh run is its own campaign.
nlohmann::json campaign_for(const CampaignOptions& o, const nlohmann::json& earlier,
                            const Invocation& inv);

/// Gathers one realisation's cases (real.out/cases/<case>/case.json; a case without one is a
/// record `<case>/run` that fails, with its log's tail) into real.out/results.json: the
/// records scored and their expectations applied, the aggregate records, the counts
/// (passed, unexpected_outcomes, improvements, cases_failed_to_run), the runs, the trade
/// table or the extremes list of those suites; returns it.
nlohmann::json gather_realisation(const CampaignOptions& o, const std::vector<CaseSpec>& cases,
                                  const Realisation& real, const Ended& ended,
                                  const Invocation& inv);

/// out_dir/results.json of a --seeds run from its realisations' results (ensemble_records,
/// with the counts passed, failed, undecided, unexpected_outcomes, improvements, the seeds and
/// their folders); returns it.
nlohmann::json ensemble_results(const CampaignOptions& o,
                                const std::vector<std::pair<std::uint64_t, nlohmann::json>>& per_seed,
                                const Invocation& inv, const std::filesystem::path& out_dir,
                                double confidence = 0.95);

/// Whether an ensemble record contradicts its expectation (is_regression's rule on the
/// verdict and the mean): an expected pass whose verdict is fail, or a record expected within
/// a range ("scatter", or "fail" unless its verdict is pass: an improvement) whose mean is
/// outside it. An undecided expected pass is not a regression: it is listed with the n that
/// would decide it.
bool is_ensemble_regression(const nlohmann::json& record);

}  // namespace fluidbed::verification

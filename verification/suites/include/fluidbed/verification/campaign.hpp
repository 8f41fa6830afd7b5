#pragma once
// A suite's campaign over realisations (issue 39): `fluidbed verify --seeds 1-5` runs every
// case at each particles.seed into OUT/seed-<s>/ (a one-seed suite folder each, with its own
// results.json, packing cache and shared pasts), and OUT/results.json holds one record per
// record name over the seeds: its realisations, the mean, the spread, the confidence interval
// of the mean deviation from theory and the verdict from it (ensemble.hpp: pass, fail, or
// undecided with the n that would decide it). Pure functions on results objects.
#include <nlohmann/json.hpp>

#include <cstdint>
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

/// Whether an ensemble record contradicts its expectation (is_regression's rule on the
/// verdict and the mean): an expected pass whose verdict is fail, or a record expected within
/// a range ("scatter", or "fail" unless its verdict is pass: an improvement) whose mean is
/// outside it. An undecided expected pass is not a regression: it is listed with the n that
/// would decide it.
bool is_ensemble_regression(const nlohmann::json& record);

}  // namespace fluidbed::verification

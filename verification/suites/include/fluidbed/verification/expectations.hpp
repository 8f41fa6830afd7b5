#pragma once
// The suites' expectations as data: verification/gold/expectations.json (its "doc" says what
// each entry holds). Every record outcome other than a pass that a suite expects (a
// scatter-limited record's range, a bounded expected failure with its tested cause) is an
// entry there, not C++: a re-measurement edits the file and needs no rebuild. The folder is
// $FLUIDBED_GOLD_DIR where set, else the source tree's verification/gold (compiled in).
#include "fluidbed/verification/suites.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace fluidbed::verification {

/// The gold folder: $FLUIDBED_GOLD_DIR, else the source tree's verification/gold.
std::filesystem::path gold_dir();

/// The expectations of one record owner (a case's name, or an aggregate's: <group>-fit,
/// <group>-transition) in `suite`: the entries of that suite and of suite "*", in file order,
/// each with its range (given, or widened_range of its realisations) and its reason composed
/// as scatter_by_realisations / bounded_failure compose it. The file is read once; a missing
/// or malformed file, an unknown key, a kind other than scatter or fail, a fail without a range
/// or realisations, a scatter without realisations or a reversed range is a
/// std::invalid_argument naming the file, the entry and the key.
std::vector<Expectation> expectations_for(const std::string& suite, const std::string& owner);

/// Parses an expectations document (the file's content) into (suite, owner, expectation)
/// rows, with the same checks; `source` names it in errors. For tests.
struct ExpectationRow {
  std::string suite, owner;
  Expectation expectation;
};
std::vector<ExpectationRow> parse_expectations(const std::string& text, const std::string& source);

}  // namespace fluidbed::verification

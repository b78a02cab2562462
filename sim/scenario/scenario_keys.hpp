#pragma once
/// The scenario as a flat set of dotted keys ("plant.Ra", "controller.k1", ...): how YAML files and
/// `--set key=value` reach the Scenario struct, with errors that name the key, the bad value and the
/// valid range.
///
/// Validation happens in two places. Each key's own range (a probability in [0, 1], a mass > 0, ...) is
/// checked when the key is set, so a bad value is reported where it was written, whether or not the run
/// uses the key. Constraints between keys (the event-loop micro step dividing T, a resume after its stop,
/// the controllers accepting the combination, ...) can only be judged once every file and override has
/// been applied: validate_scenario() checks them, and the caller runs it last.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// A scenario key that does not exist, a value that does not parse or is out of range, keys that do not fit
/// together, or a file that cannot be read. The message is one line.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Sets one key from its text value ("0.5", "1,2,3", "[1, 2, 3]", "rk4", "true") and checks it against the
/// key's own range at once. Throws ScenarioError naming the key, the value and the range on an unknown key,
/// a value that does not parse, a non-finite number or one out of range. Constraints between keys are left
/// to validate_scenario().
void set_scenario_key(Scenario& s, const std::string& key, const std::string& value);

/// Reads a YAML scenario file (nested maps of the dotted keys; sequences for vectors) into s, each key
/// checked as by set_scenario_key(). Does not call validate_scenario(): overrides may follow.
void load_scenario_file(Scenario& s, const std::string& path);

/// Applies one `key=value` override (as set_scenario_key()).
void apply_override(Scenario& s, const std::string& assignment);

/// Checks a scenario as a whole, after every file and override: each key's own range again (the struct may
/// have been written directly, e.g. a --goal parsed by parse_vector3()), then the constraints between keys.
/// Throws ScenarioError naming the keys involved.
void validate_scenario(const Scenario& s);

/// Every key with its current value, in a stable order (for --list-keys and the docs). Numbers are printed as
/// the shortest text that reads back to the same double.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> scenario_keys(const Scenario& s);

/// The values a key accepts, as the error messages state them ("a probability in [0, 1]"). Throws
/// ScenarioError on an unknown key.
[[nodiscard]] std::string scenario_key_range(const std::string& key);

/// Parses "x,y,theta" (or "[x, y, theta]") into three finite numbers; throws ScenarioError naming `what`.
/// No range is applied here: validate_scenario() checks the pose it ends up in.
[[nodiscard]] Eigen::Vector3d parse_vector3(const std::string& what, const std::string& text);

/// Parses a random seed: a decimal integer in [0, 2^64 - 1], surrounding blanks allowed. Negative numbers,
/// a sign, fractions, exponents, other text and overflow throw ScenarioError naming `what` and the range.
[[nodiscard]] std::uint64_t parse_seed(const std::string& what, const std::string& text);

/// Parses a count: a decimal integer in [lo, hi], with parse_seed's rules and messages.
[[nodiscard]] unsigned parse_count(const std::string& what, const std::string& text, unsigned lo,
                                   unsigned hi);

}  // namespace diffbot::sim

// Scenario files (YAML): reading with file:line errors, `--set` overrides, and writing back as YAML
// or JSON. The keys are the field lists of params.h; docs/scenario-reference.md documents them.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

#include "ftq/params.h"
#include "ftq/simulate.h"

namespace ftq {

/// The built-in scenario: the paper's Section IV with Table 1 gains and the safeguard on.
Scenario DefaultScenario();

/// A rule of the command that reads the scenario, beyond Scenario::Validate() (e.g. `ftquad bound`:
/// the gains must give a bound that is a number). A FieldError it throws becomes a ConfigError at
/// the line (or --set) of its key, like a Validate() error.
using ScenarioCheck = std::function<void(const Scenario&)>;

/// Reads a scenario from YAML text. Keys absent from the text keep the defaults of DefaultScenario.
/// `overrides` are "key.path=value" strings applied on top. Throws ConfigError.
Scenario ParseScenario(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides = {},
                       const ScenarioCheck& check = {});
/// `base` with "key.path=value" overrides on top: the same rules and messages as ParseScenario's
/// (ParseScenario(ScenarioToYaml(base), file, overrides) gives the same scenario, slower). `file`
/// names the scenario in messages that are not about an override.
Scenario OverrideScenario(const Scenario& base, const std::vector<std::string>& overrides,
                          const std::string& file, const ScenarioCheck& check = {});
/// Reads a file, or the default scenario when `path` is empty.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {},
                      const ScenarioCheck& check = {});

std::string ScenarioToYaml(const Scenario& s);
nlohmann::json ScenarioToJson(const Scenario& s);
nlohmann::json MetricsToJson(const Metrics& m);
/// summary.json of `ftquad simulate` (docs/scenario-reference.md): the result record
/// (result_record.h) with the replay command of `scenario_file` (empty: the built-in scenario) and
/// `overrides`, its format, final_state and the resolved scenario.
nlohmann::json SimulationSummaryToJson(const Scenario& s, const InstanceResult& r,
                                       const std::string& scenario_file,
                                       const std::vector<std::string>& overrides);

}  // namespace ftq

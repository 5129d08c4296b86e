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
/// Reads a file, or the default scenario when `path` is empty.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {},
                      const ScenarioCheck& check = {});

std::string ScenarioToYaml(const Scenario& s);
nlohmann::json ScenarioToJson(const Scenario& s);
nlohmann::json MetricsToJson(const Metrics& m);

}  // namespace ftq

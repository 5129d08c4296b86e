// ftquad bound [--scenario FILE] [--set key.path=value ...] [--eta η] [--json]
//
// The three fixed-time bounds for the attitude and the position subsystem with every intermediate
// constant, from the scenario's gains: Lemma 4 as printed (SPEC §5), the corrected Lemma 4 and the
// least upper bound T* (SPEC §5a). Invalid gains (μ ≤ 1, ν ≥ 1, a gain ≤ 0), and gains whose bound
// is not a finite number (β_att = 1e-320), are an error with the file and line, exit code 2.
#include <iostream>
#include <memory>

#include "commands.h"
#include "ftq/fixed_time_bound.h"
#include "ftq/scenario_io.h"
#include "ftq/verify/bound_report.h"
#include "ftq/yaml_fields.h"
#include "output.h"

namespace ftq::cli {
namespace {

struct BoundArgs {
  std::string scenario;
  std::vector<std::string> overrides;
  double eta = 0.5;
  bool json = false;
};

int RunBound(const BoundArgs& a) {
  FixedTimeBounds b;
  try {
    b = verify::ScenarioBounds(
        [&](const ScenarioCheck& check) { return LoadScenario(a.scenario, a.overrides, check); }, a.eta);
  } catch (const ConfigError& e) {
    std::cerr << "ftquad bound: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {  // --eta outside (0, 1)
    std::cerr << "ftquad bound: " << e.what() << '\n';
    return kExitBadInput;
  }
  if (a.json) {
    std::cout << verify::FixedTimeBoundsToJson(b).dump(2) << '\n';
  } else {
    std::cout << "Fixed-time bounds (SPEC 5, 5a): Vdot <= -rho_h~ V^mu - rho_l V^nu + C\n"
              << verify::FormatBoundTable(b);
  }
  return kExitOk;
}

}  // namespace

void AddBoundCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<BoundArgs>();
  CLI::App* cmd = app.add_subcommand("bound", "T_max of Lemma 4 (printed, corrected) and T*, with every constant, per subsystem");
  cmd->add_option("--scenario", args->scenario, "Scenario file (YAML); default: built-in paper scenario");
  cmd->add_option("--set", args->overrides, "Override a scenario key: key.path=value (repeatable)");
  cmd->add_option("--eta", args->eta, "Lemma 4's eta, 0 < eta < 1")->capture_default_str();
  cmd->add_flag("--json", args->json, "Print {\"attitude\": {...}, \"position\": {...}} as JSON");
  cmd->callback([args, &run] { run = [args] { return RunBound(*args); }; });
}

FTQ_REGISTER_COMMAND(AddBoundCommand);

}  // namespace ftq::cli

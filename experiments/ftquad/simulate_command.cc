// ftquad simulate [--scenario FILE] --out DIR [--set key.path=value ...]
#include <iostream>

#include "commands.h"
#include "ftq/result_record.h"
#include "ftq/scenario_io.h"
#include "ftq/simulate.h"
#include "ftq/yaml_fields.h"
#include "output.h"

namespace ftq::cli {
namespace {

struct SimulateArgs {
  std::string scenario;
  std::string out;
  std::vector<std::string> overrides;
  bool force = false;
};

int RunSimulate(const SimulateArgs& a) {
  Scenario s;
  try {
    s = LoadScenario(a.scenario, a.overrides);
  } catch (const ConfigError& e) {
    std::cerr << "ftquad simulate: " << e.what() << '\n';
    return kExitBadInput;
  }
  try {
    const BatchResult res = SimulateBatch(ProblemFromScenario(s, /*record=*/true));
    const InstanceResult& r = res.instances[0];
    WriteInstanceOutputs(a.out, a.force, {a.scenario}, SimulationSummaryToJson(s, r, a.scenario, a.overrides), r,
                         res.recordings[0], s.simulation, "flight");
  } catch (const std::exception& e) {
    std::cerr << "ftquad simulate: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void AddSimulateCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate one scenario (default: the paper's Section IV)");
  cmd->add_option("--scenario", args->scenario, "Scenario file (YAML); default: built-in paper scenario");
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--set", args->overrides, "Override a scenario key: key.path=value (repeatable)");
  AddForceFlag(cmd, args->force);
  cmd->callback([args, &run] { run = [args] { return RunSimulate(*args); }; });
}

FTQ_REGISTER_COMMAND(AddSimulateCommand);

}  // namespace ftq::cli

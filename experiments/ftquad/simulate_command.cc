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
    const auto out = OpenOutputDir(a.out, a.force, {"summary.json", "trajectory.csv"});
    out->RecordInput(a.scenario);
    const BatchResult res = SimulateBatch(ProblemFromScenario(s, /*record=*/true));
    const InstanceResult& r = res.instances[0];
    const nlohmann::json summary = SimulationSummaryToJson(s, r, a.scenario, a.overrides);
    out->WriteJson("summary.json", summary);
    CsvWriter csv(*out, "trajectory.csv", kRecordHeader);
    for (const RecordRow& row : res.recordings[0].rows) csv.Row(row.data(), kRecordColumns);
    csv.Commit();
    out->Finish();
    std::cout << "status " << summary["status"].get<std::string>();
    if (r.diverged()) std::cout << " at t = " << r.diverged_at << " s: " << DescribeCause(r, s.simulation);
    std::cout << "\nrms position error " << r.metrics.rms_position << " m, max "
              << r.metrics.max_position << " m\nwrote " << a.out << "/summary.json and "
              << a.out << "/trajectory.csv\n";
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

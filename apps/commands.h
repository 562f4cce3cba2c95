// The `ncslam` subcommands. Each Add*Command registers one subcommand on the CLI11 app, with
// its options and a callback that does the work; errors are thrown as std::exception and
// printed by main() as "ncslam: error: ...".
#pragma once

namespace CLI {
class App;
}

namespace ncslam::apps {

void AddBenchCommand(CLI::App& app);
void AddDemoCommand(CLI::App& app);
void AddEvalCommand(CLI::App& app);
void AddGenerateCommand(CLI::App& app);
void AddTrackCommand(CLI::App& app);
void AddTrfeCommand(CLI::App& app);
// `trfe fit-origin`, registered on the `trfe` subcommand by AddTrfeCommand.
void AddTrfeFitOriginCommand(CLI::App& trfe);

}  // namespace ncslam::apps

// ncslam: model-free pose tracking and reconstruction of a non-cooperative spacecraft.
// Thin entry point: registers the subcommands and turns exceptions into clear messages.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "apps/commands.h"
#include "ncslam/pipeline/heap_tuning.h"

int main(int argc, char** argv) {
  // Per-frame image buffers stay in the heap instead of costing page faults every frame.
  ncslam::KeepLargeBlocksInHeap();
  CLI::App app{
      "ncslam: 6-DoF pose tracking and 3D reconstruction of an unknown spacecraft from RGB-D "
      "sequences.\nRun `ncslam <subcommand> --help` for the options of each subcommand."};
  app.require_subcommand(1);
  ncslam::apps::AddBenchCommand(app);
  ncslam::apps::AddDemoCommand(app);
  ncslam::apps::AddEvalCommand(app);
  ncslam::apps::AddGenerateCommand(app);
  ncslam::apps::AddTrackCommand(app);
  ncslam::apps::AddTrfeCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "ncslam: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

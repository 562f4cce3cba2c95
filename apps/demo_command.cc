// `ncslam demo`: the README's main job. Until the tracker lands it says so and exits cleanly.
#include <CLI/CLI.hpp>

#include <iostream>

#include "apps/commands.h"

namespace ncslam::apps {

void AddDemoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo", "Generate a short synthetic rendezvous sequence, track it and score it.");
  cmd->callback([] {
    std::cout << "ncslam demo: the tracking pipeline is not built yet (see the open issues).\n"
                 "Available now: `ncslam eval` scores pose estimates against ground truth.\n";
  });
}

}  // namespace ncslam::apps

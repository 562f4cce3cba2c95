// LoadTrackerConfig (frontends/tracker_config.h) on arbitrary bytes as a config file: a config
// that ValidateTrackerConfig accepts and whose YAML form (TrackerConfigYaml, what run.yaml and
// --print-config write) loads back to the same config; or a runtime_error naming the file.
#include "ncslam/frontends/tracker_config.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ncslam;
  const auto path = fuzz::WriteInput("config.yaml", data, size);
  TrackerConfig config;
  if (!fuzz::ReadsOrFailsNaming(path.string(), [&] { config = LoadTrackerConfig(path); })) {
    return 0;
  }
  const std::string yaml = TrackerConfigYaml(config, false);
  const auto copy = fuzz::ScratchDir::Path() / "config_copy.yaml";
  fuzz::WriteBytes(copy, yaml);
  TrackerConfig back;
  try {
    back = LoadTrackerConfig(copy);
  } catch (const std::exception& e) {
    fuzz::Finding(std::string("the YAML form of a loaded config does not load: ") + e.what());
  }
  if (TrackerConfigYaml(back, false) != yaml) {
    fuzz::Finding("the YAML form of a loaded config loads to another config");
  }
  return 0;
}

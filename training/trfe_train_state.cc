#include "ncslam/training/trfe_train_state.h"

#include <ATen/CPUGeneratorImpl.h>
#include <fmt/format.h>

#include <cstdint>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "ncslam/frontends/trfe/trfe_weights.h"

namespace ncslam::trfe {
namespace {

const char* const kVersionKey = "ncslam_trfe_train_state";
constexpr int64_t kVersion = 1;

torch::Tensor Bytes(const std::string& text) {
  auto t = torch::empty({static_cast<int64_t>(text.size())}, torch::kUInt8);
  std::copy(text.begin(), text.end(), t.data_ptr<uint8_t>());
  return t;
}

std::string Text(const torch::Tensor& bytes) {
  const torch::Tensor b = bytes.contiguous().to(torch::kUInt8);
  const auto* data = b.data_ptr<uint8_t>();
  return std::string(data, data + b.numel());
}

std::set<std::string> Lines(const std::string& text) {
  std::set<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.insert(line);
  return lines;
}

// The fingerprint is opaque text (the command writes one option per line): the lines each side
// has and the other lacks.
std::string Difference(const std::string& saved, const std::string& now) {
  const std::set<std::string> a = Lines(saved), b = Lines(now);
  std::string text;
  for (const std::string& line : a) {
    if (!b.count(line)) text += fmt::format("\n  in the state: {}", line);
  }
  for (const std::string& line : b) {
    if (!a.count(line)) text += fmt::format("\n  now:          {}", line);
  }
  return text;
}

}  // namespace

std::filesystem::path TrainStatePath(const std::filesystem::path& checkpoint) {
  return checkpoint.string() + ".state";
}

void SaveTrainState(const std::filesystem::path& path, TrfeNet& net, torch::optim::Adam& optimizer,
                    const TrainProgress& progress, const std::string& fingerprint) {
  try {
    torch::serialize::OutputArchive archive, network, adam;
    archive.write(kVersionKey, torch::tensor(kVersion));
    archive.write("epochs_done", torch::tensor(static_cast<int64_t>(progress.epochs_done)));
    std::vector<int64_t> order(progress.order.begin(), progress.order.end());
    archive.write("order", torch::tensor(order, torch::kLong));
    archive.write("fingerprint", Bytes(fingerprint));
    std::ostringstream generator;
    generator << progress.rng;
    archive.write("rng", Bytes(generator.str()));
    {
      at::Generator torch_generator = at::detail::getDefaultCPUGenerator();
      std::lock_guard<std::mutex> lock(torch_generator.mutex());
      archive.write("torch_rng", torch_generator.get_state());
    }
    net->save(network);
    archive.write("network", network);
    optimizer.save(adam);
    archive.write("optimizer", adam);
    SaveArchiveWhole(archive, path);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write the training state " + path.string() + ": " + e.what());
  }
}

void LoadTrainState(const std::filesystem::path& path, const std::string& fingerprint, TrfeNet& net,
                    torch::optim::Adam& optimizer, TrainProgress& progress) {
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path.string());
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": not a readable training state (" + e.what() + ")");
  }
  torch::Tensor version;
  if (!archive.try_read(kVersionKey, version) || version.numel() != 1 ||
      version.item<int64_t>() != kVersion) {
    throw std::runtime_error(path.string() +
                             ": not a training state of this version of ncslam trfe train");
  }
  try {
    torch::Tensor saved_fingerprint, epochs, order, generator, torch_generator;
    archive.read("fingerprint", saved_fingerprint);
    const std::string saved = Text(saved_fingerprint);
    if (saved != fingerprint) {
      throw std::runtime_error(
          "was written by a training of other options (below): resume it with its own "
          "command, or remove the file to start this one afresh:" +
          Difference(saved, fingerprint));
    }
    archive.read("epochs_done", epochs);
    archive.read("order", order);
    archive.read("rng", generator);
    archive.read("torch_rng", torch_generator);
    torch::serialize::InputArchive network, adam;
    archive.read("network", network);
    archive.read("optimizer", adam);
    net->load(network);
    optimizer.load(adam);
    std::istringstream in(Text(generator));
    std::mt19937_64 restored;
    in >> restored;
    if (!in) throw std::runtime_error("its random generator state is unreadable");
    const torch::Tensor o = order.contiguous().to(torch::kLong);
    std::vector<size_t> restored_order(o.data_ptr<int64_t>(), o.data_ptr<int64_t>() + o.numel());
    if (restored_order.size() != progress.order.size()) {
      throw std::runtime_error(fmt::format("holds the order of {} training shapes, not {}",
                                           restored_order.size(), progress.order.size()));
    }
    std::vector<bool> seen(restored_order.size(), false);
    for (size_t i : restored_order) {
      if (i >= seen.size() || seen[i]) {
        throw std::runtime_error("its order of the training shapes is not a permutation");
      }
      seen[i] = true;
    }
    progress.epochs_done = static_cast<int>(epochs.item<int64_t>());
    progress.rng = restored;
    progress.order = std::move(restored_order);
    at::Generator default_generator = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(default_generator.mutex());
    default_generator.set_state(torch_generator);
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

}  // namespace ncslam::trfe

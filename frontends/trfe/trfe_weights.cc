#include "frontends/trfe/trfe_weights.h"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ncslam::trfe {
namespace {

std::string ShapeText(const std::vector<int64_t>& sizes) {
  std::string text;
  for (size_t i = 0; i < sizes.size(); ++i) text += (i ? " x " : "") + std::to_string(sizes[i]);
  return text;
}

}  // namespace

void SaveTrfeWeights(TrfeNet& net, const std::filesystem::path& path) {
  try {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    torch::serialize::OutputArchive archive;
    archive.write("ncslam_trfe_options", EncodeOptions(net->options()));
    net->save(archive);
    archive.save_to(path.string());
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write TRFE weights " + path.string() + ": " + e.what());
  }
}

TrfeNet LoadTrfeWeights(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw std::runtime_error("TRFE weights " + path.string() + ": no such file");
  }
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path.string());
  } catch (const std::exception& e) {
    throw std::runtime_error("TRFE weights " + path.string() +
                             ": not a readable torch archive (corrupt or truncated?)");
  }
  torch::Tensor encoded;
  if (!archive.try_read("ncslam_trfe_options", encoded)) {
    throw std::runtime_error("TRFE weights " + path.string() +
                             ": no ncslam_trfe_options record (not written by ncslam trfe train)");
  }
  try {
    TrfeNet net(DecodeOptions(encoded));
    // load() replaces each tensor by the stored one whatever its shape, so a file whose
    // parameters do not match its options record would only fail (or not) at inference.
    std::vector<std::pair<std::string, std::vector<int64_t>>> expected;
    for (const auto& item : net->named_parameters()) {
      expected.emplace_back(item.key(), item.value().sizes().vec());
    }
    for (const auto& item : net->named_buffers()) {
      expected.emplace_back(item.key(), item.value().sizes().vec());
    }
    net->load(archive);
    auto parameters = net->named_parameters();
    auto buffers = net->named_buffers();
    for (const auto& [name, sizes] : expected) {
      const torch::Tensor* loaded = parameters.find(name);
      if (loaded == nullptr) loaded = buffers.find(name);
      if (loaded != nullptr && loaded->sizes().vec() != sizes) {
        throw std::runtime_error(name + " has shape " + ShapeText(loaded->sizes().vec()) +
                                 ", the options record describes " + ShapeText(sizes));
      }
    }
    net->eval();
    return net;
  } catch (const std::exception& e) {
    throw std::runtime_error("TRFE weights " + path.string() + ": " + e.what());
  }
}

}  // namespace ncslam::trfe

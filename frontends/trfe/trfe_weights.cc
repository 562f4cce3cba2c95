#include "ncslam/frontends/trfe/trfe_weights.h"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ncslam::trfe {
namespace {

const char* const kOptionsKey = "ncslam_trfe_options";
const char* const kMembersKey = "ncslam_trfe_members";  // ensemble files only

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
    archive.write(kOptionsKey, EncodeOptions(net->options()));
    net->save(archive);
    archive.save_to(path.string());
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write TRFE weights " + path.string() + ": " + e.what());
  }
}

void SaveTrfeEnsemble(std::vector<TrfeNet>& nets, const std::filesystem::path& path) {
  if (nets.empty()) throw std::invalid_argument("SaveTrfeEnsemble: no network");
  try {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    torch::serialize::OutputArchive archive;
    archive.write(kMembersKey, torch::tensor(static_cast<int64_t>(nets.size())));
    for (size_t i = 0; i < nets.size(); ++i) {
      torch::serialize::OutputArchive member;
      member.write(kOptionsKey, EncodeOptions(nets[i]->options()));
      nets[i]->save(member);
      archive.write("member" + std::to_string(i), member);
    }
    archive.save_to(path.string());
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write TRFE weights " + path.string() + ": " + e.what());
  }
}

namespace {

// One network from an archive holding its options record and its tensors.
TrfeNet LoadMember(torch::serialize::InputArchive& archive) {
  torch::Tensor encoded;
  if (!archive.try_read(kOptionsKey, encoded)) {
    throw std::runtime_error("no ncslam_trfe_options record (not written by ncslam trfe train)");
  }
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
}

}  // namespace

std::vector<TrfeNet> LoadTrfeEnsemble(const std::filesystem::path& path) {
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
  try {
    torch::Tensor count;
    if (!archive.try_read(kMembersKey, count)) return {LoadMember(archive)};  // one network
    const int64_t members = count.item<int64_t>();
    if (members < 1) throw std::runtime_error("an ensemble of no network");
    std::vector<TrfeNet> nets;
    for (int64_t i = 0; i < members; ++i) {
      torch::serialize::InputArchive member;
      if (!archive.try_read("member" + std::to_string(i), member)) {
        throw std::runtime_error("ensemble member " + std::to_string(i) + " missing");
      }
      try {
        nets.push_back(LoadMember(member));
      } catch (const std::exception& e) {
        throw std::runtime_error("ensemble member " + std::to_string(i) + ": " + e.what());
      }
    }
    return nets;
  } catch (const std::exception& e) {
    throw std::runtime_error("TRFE weights " + path.string() + ": " + e.what());
  }
}

TrfeNet LoadTrfeWeights(const std::filesystem::path& path) {
  std::vector<TrfeNet> nets = LoadTrfeEnsemble(path);
  if (nets.size() != 1) {
    throw std::runtime_error("TRFE weights " + path.string() + ": an ensemble of " +
                             std::to_string(nets.size()) + " networks, not one");
  }
  return nets.front();
}

}  // namespace ncslam::trfe

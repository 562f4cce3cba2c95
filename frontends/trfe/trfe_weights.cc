#include "ncslam/frontends/trfe/trfe_weights.h"

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ncslam/io/atomic_file.h"

namespace ncslam::trfe {
namespace {

const char* const kOptionsKey = "ncslam_trfe_options";
const char* const kMembersKey = "ncslam_trfe_members";  // ensemble files only
// The learned origin (trfe_origin_regressor.h), when fitted: weights (categories, rows, 3) and
// [lambda, clouds per category], both double.
const char* const kOriginKey = "ncslam_trfe_origin";
const char* const kOriginInfoKey = "ncslam_trfe_origin_info";

std::string ShapeText(const std::vector<int64_t>& sizes) {
  std::string text;
  for (size_t i = 0; i < sizes.size(); ++i) text += (i ? " x " : "") + std::to_string(sizes[i]);
  return text;
}

void WriteNetwork(torch::serialize::OutputArchive& archive, TrfeNet& net) {
  archive.write(kOptionsKey, EncodeOptions(net->options()));
  net->save(archive);
  const TrfeOriginRegressor& origin = net->origin_regressor();
  if (origin.empty()) return;
  const auto categories = static_cast<int64_t>(origin.weights.size());
  const int64_t rows = origin.weights.front().rows();
  for (const Eigen::MatrixXd& W : origin.weights) {
    if (W.rows() != rows || W.cols() != 3) {
      throw std::invalid_argument(
          "the learned origin's weights differ in shape between categories");
    }
  }
  auto weights = torch::empty({categories, rows, 3}, torch::kDouble);
  auto info = torch::empty({categories + 1}, torch::kDouble);
  auto w = weights.accessor<double, 3>();
  auto i = info.accessor<double, 1>();
  i[0] = origin.lambda;
  for (int64_t k = 0; k < categories; ++k) {
    for (int64_t r = 0; r < rows; ++r) {
      for (int64_t c = 0; c < 3; ++c) w[k][r][c] = origin.weights[k](r, c);
    }
    i[k + 1] = k < static_cast<int64_t>(origin.clouds.size()) ? origin.clouds[k] : 0.0;
  }
  archive.write(kOriginKey, weights);
  archive.write(kOriginInfoKey, info);
}

}  // namespace

// `trfe train` rewrites its weights after every epoch: a run killed while writing must leave the
// last epoch's file, not a truncated one. Through a stream, so that the archive's records are
// named "archive/..." whatever the file is called (torch names them after the file, which
// would make the same weights under a temporary name another file).
void SaveArchiveWhole(torch::serialize::OutputArchive& archive, const std::filesystem::path& path) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ostringstream bytes;
  archive.save_to(bytes);
  io::WriteFileAtomically(path, bytes.str());
}

void SaveTrfeWeights(TrfeNet& net, const std::filesystem::path& path) {
  try {
    torch::serialize::OutputArchive archive;
    WriteNetwork(archive, net);
    SaveArchiveWhole(archive, path);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write TRFE weights " + path.string() + ": " + e.what());
  }
}

void SaveTrfeEnsemble(std::vector<TrfeNet>& nets, const std::filesystem::path& path) {
  if (nets.empty()) throw std::invalid_argument("SaveTrfeEnsemble: no network");
  try {
    torch::serialize::OutputArchive archive;
    archive.write(kMembersKey, torch::tensor(static_cast<int64_t>(nets.size())));
    for (size_t i = 0; i < nets.size(); ++i) {
      torch::serialize::OutputArchive member;
      WriteNetwork(member, nets[i]);
      archive.write("member" + std::to_string(i), member);
    }
    SaveArchiveWhole(archive, path);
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
  torch::Tensor origin, info;
  if (archive.try_read(kOriginKey, origin)) {
    const int64_t rows = net->FeatureWidth() + kOriginQuantileFeatures + 1;
    if (!archive.try_read(kOriginInfoKey, info) || origin.dim() != 3 ||
        origin.size(0) != net->options().num_categories || origin.size(1) != rows ||
        origin.size(2) != 3 || info.numel() != origin.size(0) + 1) {
      throw std::runtime_error("the learned origin (" + std::string(kOriginKey) + ") has shape " +
                               ShapeText(origin.sizes().vec()) + ", the network needs " +
                               std::to_string(net->options().num_categories) + " x " +
                               std::to_string(rows) + " x 3 and its info record");
    }
    origin = origin.to(torch::kDouble).contiguous();
    info = info.to(torch::kDouble).contiguous();
    auto w = origin.accessor<double, 3>();
    auto i = info.accessor<double, 1>();
    TrfeOriginRegressor regressor;
    regressor.lambda = i[0];
    for (int64_t k = 0; k < origin.size(0); ++k) {
      Eigen::MatrixXd W(rows, 3);
      for (int64_t r = 0; r < rows; ++r) {
        for (int64_t c = 0; c < 3; ++c) W(r, c) = w[k][r][c];
      }
      regressor.weights.push_back(W);
      regressor.clouds.push_back(static_cast<int>(i[k + 1]));
    }
    net->set_origin_regressor(std::move(regressor));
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

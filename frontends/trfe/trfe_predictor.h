// TRFE-Net inference behind a Torch-free header (the tracker and the CLI include this one): a
// cloud of points with normals in any frame and scale in, the body frame of the target out.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ncslam/frontends/trfe/pca_frame.h"

namespace ncslam::trfe {

inline constexpr int kTrfeCloudPoints = 2048;  // the cloud size of training and inference

struct TrfePrediction {
  int category = 0;  // trfe_categories.h
  std::string category_name;
  std::vector<double> probabilities;  // per category, softmax of the classifier
  double confidence = 0.0;            // probability of the chosen category
  // With the direction head: the probability of the chosen directions of the axes the
  // category defines (X and Y for nosym, X for axial), their product; 1 for twofold and for
  // networks without the head.
  double direction_confidence = 1.0;
  Eigen::Matrix3d R_cloud_trf = Eigen::Matrix3d::Identity();  // columns: body X, Y, Z
  double milliseconds = 0.0;  // inference time, preprocessing included
  // The input cloud's centroid and largest radius (its frame and units), as NormaliseCloud
  // used them; zero for batch predictions of already normalised clouds.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double scale = 0.0;
  // The learned TRF origin (trfe_origin_regressor.h): where the whole target's surface centroid
  // lies, in the input cloud's frame and units (the normalised frame for batch predictions).
  // Only for weights with a learned origin; an ensemble averages the members that have one.
  bool has_origin = false;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  // With a part head (TrfeNetOptions::part_classes): the encoder's centres, points of the input
  // cloud in its frame and units (the normalised frame for batch predictions), and the part the
  // head names for each (its most probable class, sim::SpacecraftPart's order). From the first
  // member's first view; empty for weights without a part head.
  std::vector<Eigen::Vector3d> centres;
  std::vector<int> centre_part;
};

// Centres a cloud on its centroid, scales it to unit maximum radius and resamples it to
// num_points (a fixed-seed random subset, or repetition when it has fewer). Returns the
// centroid and scale used (p_normalised = (p - centroid) / scale). Throws
// std::invalid_argument for fewer than 16 points, non-finite values or zero extent.
CloudMatrix6f NormaliseCloud(const CloudMatrix6f& cloud, int num_points, std::uint64_t seed,
                             Eigen::Vector3d* centroid = nullptr, double* scale = nullptr);

class TrfePredictor {
 public:
  // Throws std::runtime_error naming the file (see trfe_weights.h); an ensemble file's members
  // are all used (PredictEnsemble). views: the principal-axes flips each cloud is predicted
  // from and combined (1..4; 0: 4 for weights trained with flip views, else 1; see
  // TrfeNetOptions::flip_views); std::invalid_argument for views a network cannot have.
  explicit TrfePredictor(const std::filesystem::path& weights, int views = 0);
  ~TrfePredictor();
  TrfePredictor(TrfePredictor&&) noexcept;
  TrfePredictor& operator=(TrfePredictor&&) noexcept;

  TrfePrediction Predict(const CloudMatrix6f& cloud) const;
  std::string Describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The default weights shipped with the source tree (models/trfe_net.pt), or empty when absent.
std::filesystem::path DefaultTrfeWeights();

}  // namespace ncslam::trfe

#include "ncslam/pipeline/mesh_trf_prediction.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "ncslam/eval/primitive_meshes.h"
#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/frontends/trfe/trfe_weights.h"
#include "ncslam/io/mesh.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam {
namespace {

// A predictor with a small untrained network: arbitrary but deterministic answers.
trfe::TrfePredictor SmallPredictor() {
  test::ScopedTempDir dir;
  trfe::TrfeNet net(test::SmallNetOptions());
  trfe::SaveTrfeWeights(net, dir.path() / "w.pt");
  return trfe::TrfePredictor(dir.path() / "w.pt");
}

TrfPrediction Latest() {
  TrfPrediction latest;
  latest.coverage = 0.42;
  latest.keyframes = 17;
  latest.origin = Eigen::Vector3d(1.0, -2.0, 0.5);
  return latest;
}

// The record carries the pool's context and origin, and the prediction turns with the mesh:
// the samples of a rotated mesh are the rotated samples, and the network's input frame follows
// them, so the predicted body frame is rotated the same way (up to the category's answers).
TEST(PredictOnMesh, ThePredictionTurnsWithTheMesh) {
  const trfe::TrfePredictor predictor = SmallPredictor();
  const io::Mesh box = eval::MakeBox(Eigen::Vector3d(3.0, 1.2, 0.7));
  const TrfPrediction a = PredictOnMesh(box, predictor, Latest(), 299);
  EXPECT_EQ(a.trigger, "model mesh");
  EXPECT_EQ(a.frame_index, 299);
  EXPECT_EQ(a.cloud_points, kMeshTrfSamples);
  EXPECT_EQ(a.keyframes, 17);
  EXPECT_DOUBLE_EQ(a.coverage, 0.42);
  EXPECT_EQ(a.origin, Latest().origin);
  EXPECT_DOUBLE_EQ(a.input_weight, 1.0);  // the caller sets it

  const Eigen::Matrix3d R = test::AngleAxis(1.1, Eigen::Vector3d(1.0, 2.0, -0.5).normalized());
  const io::Mesh turned =
      io::TransformMesh(SE3(Eigen::Quaterniond(R), Eigen::Vector3d(4.0, 0.0, -1.0)), box);
  const TrfPrediction b = PredictOnMesh(turned, predictor, Latest(), 299);
  ASSERT_EQ(b.prediction.category, a.prediction.category);
  EXPECT_LT(trfe::CategoryRotationError(b.prediction.R_cloud_trf, R * a.prediction.R_cloud_trf,
                                        a.prediction.category),
            1e-3);
}

TEST(PredictOnMesh, AMeshWithoutAreaIsAClearError) {
  const trfe::TrfePredictor predictor = SmallPredictor();
  io::Mesh cloud;
  cloud.vertices = eval::MakeBox(Eigen::Vector3d::Ones()).vertices;  // no triangles
  EXPECT_THROW(PredictOnMesh(cloud, predictor, Latest(), 0), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam

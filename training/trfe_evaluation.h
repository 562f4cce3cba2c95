// Scoring of TRFE-Net and of the PCA baseline on held-out procedural shapes (the paper's
// Table II): per category the mean and median rotation error, minimised over the accepted
// answers of the true shape category, and the classifier's accuracy.
// Heavy header (Torch): frontends/trfe and apps only.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "ncslam/frontends/trfe/trfe_net.h"
#include "ncslam/sim/trfe_dataset.h"
#include "ncslam/training/trfe_scores.h"

namespace ncslam::trfe {

// The first shapes_per_category shapes of each category of a split that `selection` takes
// (sim::TrfeSplitSeeds), category by category; a category none of whose families are selected
// has none. `shape` says how each is sampled (sim::TrfeShapeOptions: the back faces).
std::vector<sim::TrfeShape> MakeTrfeShapes(sim::TrfeSplit split, int shapes_per_category,
                                           const sim::TrfeShapeSelection& selection = {},
                                           const sim::TrfeShapeOptions& shape = {});

// clouds_per_shape clouds of each shape of MakeTrfeShapes, in its order.
std::vector<sim::TrfeCloud> MakeTrfeClouds(sim::TrfeSplit split, int shapes_per_category,
                                           int clouds_per_shape,
                                           const sim::TrfeCloudOptions& options, std::uint64_t seed,
                                           const sim::TrfeShapeSelection& selection = {},
                                           const sim::TrfeShapeOptions& shape = {});

// Scores from per-cloud errors and line errors (LineRotationError; radians) and whether the
// category was right.
TrfeScores Summarise(const std::vector<sim::TrfeCloud>& clouds, const std::vector<double>& errors,
                     const std::vector<double>& line_errors, const std::vector<bool>& correct,
                     double milliseconds_per_cloud);

// views: as PredictBatch (0: the network's default).
TrfeScores EvaluateTrfeNet(TrfeNetImpl& net, const std::vector<sim::TrfeCloud>& clouds,
                           int batch_size = 32,
                           const std::function<void(int done, int total)>& progress = {},
                           int views = 0);
// The same for an ensemble (PredictEnsemble).
TrfeScores EvaluateTrfeEnsemble(const std::vector<TrfeNetImpl*>& nets,
                                const std::vector<sim::TrfeCloud>& clouds, int batch_size = 32,
                                const std::function<void(int done, int total)>& progress = {},
                                int views = 0);
TrfeScores EvaluatePcaBaseline(const std::vector<sim::TrfeCloud>& clouds);

}  // namespace ncslam::trfe

// Fitting and scoring the learned TRF origin (frontends/trfe/trfe_origin_regressor.h) on
// rendered clouds (trfe_rendered_cloud.h): partial, merged keyframe clouds made the way the
// tracker makes them, whose true surface centroid (the TRF origin) is known. The network is
// frozen: only the per-category ridge regressions on its features are fitted.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/frontends/trfe/trfe_net.h"
#include "ncslam/sim/trfe_dataset.h"

namespace ncslam::trfe {

// Fits `net`'s learned origin on `clouds` (each with its true category, centroid and scale:
// the true origin is -centroid / scale in the normalised frame) and sets it on the network;
// clouds of a category the network does not have are left out. lambda: the ridge weight per
// cloud (trfe_origin_regressor.h). progress(done, total) per batch. Throws
// std::invalid_argument for no clouds (of the network's categories) or a lambda that is not
// positive.
TrfeOriginRegressor FitTrfeOrigin(TrfeNetImpl& net, const std::vector<sim::TrfeCloud>& clouds,
                                  double lambda, int batch_size = 32,
                                  const std::function<void(int done, int total)>& progress = {});

// Mean origin errors in shape radii (TrfeCloud::shape_radius), per true category and over all:
//   seen              the area-uniform centroid of the cloud (the tracker without a learned
//                     origin, before centring)
//   seen_centred      the same centred along the axes the predicted category's symmetries
//                     reverse, in the predicted frame (the tracker's symmetric_origin)
//   learned           the network's learned origin (NaN where the networks have none)
//   learned_centred   the learned origin centred the same way (the tracker with both)
struct TrfeOriginScore {
  double seen = 0.0, seen_centred = 0.0, learned = 0.0, learned_centred = 0.0;
  int clouds = 0;
};
struct TrfeOriginScores {
  std::array<TrfeOriginScore, kNumCategories> per_category;
  TrfeOriginScore all;
};
TrfeOriginScores ScoreTrfeOrigin(const std::vector<TrfeNetImpl*>& nets,
                                 const std::vector<sim::TrfeCloud>& clouds, int batch_size = 32,
                                 const std::function<void(int done, int total)>& progress = {});

}  // namespace ncslam::trfe

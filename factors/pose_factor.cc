// The helper is header-only; this file compiles it with the library (the header stands on its
// own) and instantiates the double pose once, which the library's own code and tests reuse.
#include "ncslam/factors/pose_factor.h"

namespace ncslam {

template class PoseT<double>;

}  // namespace ncslam

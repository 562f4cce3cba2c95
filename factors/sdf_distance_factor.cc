#include "ncslam/factors/sdf_distance_factor.h"

#include "ncslam/factors/sdf_surface_factor.h"

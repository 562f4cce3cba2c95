#include "ncslam/factors/field_curvature_factor.h"

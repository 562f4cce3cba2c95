#include "ncslam/factors/field_prior_factor.h"

#include "ncslam/factors/photometric_factor.h"

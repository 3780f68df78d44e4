// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_PRECOMP_HPP
#define OPENCV_STEREO_UNCERTAINTY_PRECOMP_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Dense>

#include "opencv2/core.hpp"
#include "opencv2/core/utility.hpp"
#include "opencv2/calib3d.hpp"
#include "opencv2/stereo_uncertainty.hpp"

#endif  // OPENCV_STEREO_UNCERTAINTY_PRECOMP_HPP

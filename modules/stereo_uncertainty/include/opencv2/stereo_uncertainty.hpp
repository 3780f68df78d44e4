// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_HPP
#define OPENCV_STEREO_UNCERTAINTY_HPP

#include "opencv2/stereo_uncertainty/models.hpp"
#include "opencv2/stereo_uncertainty/triangulation.hpp"
#include "opencv2/stereo_uncertainty/propagation.hpp"
#include "opencv2/stereo_uncertainty/point_sampling.hpp"
#include "opencv2/stereo_uncertainty/measurements.hpp"
#include "opencv2/stereo_uncertainty/io.hpp"
#include "opencv2/stereo_uncertainty/utility.hpp"
#include "opencv2/stereo_uncertainty/budget.hpp"
#include "opencv2/stereo_uncertainty/design.hpp"
#include "opencv2/stereo_uncertainty/calibration.hpp"

/**
@defgroup stereo_uncertainty Error estimation for stereoscopic measuring systems

This module predicts how wrong the measurements of a stereoscopic system are: given the error of
the image points and the error of the calibration, it estimates the bias, covariance and confidence
intervals of triangulated 3D points and of geometric measurements made from them. It implements
@cite Gorevoy2018 (A.V. Gorevoy, V.Ya. Kolyuchkin, A.S. Machikhin, "Estimation of the geometrical
measurement error at the stage of stereoscopic system design", Computer Optics 42(6), 2018) for
two-camera rigs (pinhole model) and for single-sensor prism endoscopes (a non-central ray-tracing
model).

### Conventions
- **Views** are numbered from zero (the paper counts from 1). A view is one image of the scene:
  one camera of a rig, or one channel (image half) of a prism endoscope.
- **Frames.** World points are in the world frame of the model. For a rig read from
  `cv::stereoCalibrate` output the world frame is camera 1's frame (view 0). A transform named
  `viewFromWorld` maps world-frame coordinates into the view frame: \f$x_v = R x_w + t\f$.
- **Units.** Lengths in millimetres (whatever unit the calibration used, consistently), angles in
  radians, image coordinates and image-noise sigmas in pixels.
- **Pixel origin.** As in OpenCV, the centre of the top-left pixel is (0, 0); an image of width W
  covers u in [-0.5, W-0.5].
- **Orders.** Image points of one world point seen in N views are stacked view-major:
  (u0, v0, u1, v1, ...), and so are their covariances (2N x 2N). Each model documents the order of
  its calibration parameter vector k (ImageFormationModel::paramNames()); a calibration covariance
  refers to that order.
- **Rays** are (c, v): a point c on the ray and a unit direction v, both in the world frame.
- **Errors.** Contract violations (bad shapes, non-finite or invalid parameters) throw
  cv::Exception at entry, with a message that names the argument. Data-dependent failures (a point
  behind a view, total internal reflection, no convergence) never throw: they are reported as a
  cv::stereo_uncertainty::Status value per point, and batch calls keep going.

@{
    @defgroup stereo_uncertainty_models Image formation models
    @defgroup stereo_uncertainty_triangulation Triangulation
    @defgroup stereo_uncertainty_propagation Error propagation: linearization, unscented transform, Monte Carlo
    @defgroup stereo_uncertainty_measurements Geometric measurements and their confidence intervals
    @defgroup stereo_uncertainty_io Calibration files
    @defgroup stereo_uncertainty_utility Utilities: distribution quantiles, interval arithmetic, atomic file writes
    @defgroup stereo_uncertainty_budget Error budget: which input makes the error
    @defgroup stereo_uncertainty_design Design mode: choose a system's parameters from its predicted error
    @defgroup stereo_uncertainty_calibration Calibrating a rig with its covariance
@}
*/

/** @namespace cv::stereo_uncertainty
@brief The stereo_uncertainty module: image formation models, optimal triangulation, and the error propagation
of @cite Gorevoy2018 (see @ref stereo_uncertainty).
*/

#endif  // OPENCV_STEREO_UNCERTAINTY_HPP

// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Included by OpenCV's Python bindings (cv2.cpp, through pyopencv_custom_headers.h) in a contrib build.
// The binding generator names a nested type Outer_Inner in the code it generates (for an argument declared
// `const Triangulator::Params& params = Triangulator::Params()` it emits `Triangulator_Params params = ...`),
// so every nested CV_EXPORTS_W_SIMPLE struct that appears as a function argument needs its typedef here,
// as OpenCV's own modules do (features2d's SimpleBlobDetector_Params, phase_unwrapping's
// HistogramPhaseUnwrapping_Params). A missing one fails to compile with "'X_Y' was not declared in this scope".
#ifdef HAVE_OPENCV_STEREO_UNCERTAINTY
namespace cv {
namespace stereo_uncertainty {
typedef PrismModel::Geometry PrismModel_Geometry;
typedef Triangulator::Params Triangulator_Params;
typedef UnscentedPropagator::Params UnscentedPropagator_Params;
typedef MonteCarloPropagator::Params MonteCarloPropagator_Params;
typedef PointSamplingPropagator::Params PointSamplingPropagator_Params;
typedef MeasurementPropagator::Params MeasurementPropagator_Params;
typedef RigDesign::Params RigDesign_Params;
typedef EndoscopeDesign::Params EndoscopeDesign_Params;
typedef DesignOptimizer::Params DesignOptimizer_Params;
}  // namespace stereo_uncertainty
}  // namespace cv
#endif

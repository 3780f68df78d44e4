// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Internal helpers shared by the implementation files: argument conversion and checks.
#ifndef OPENCV_STEREO_UNCERTAINTY_ARRAY_UTILS_HPP
#define OPENCV_STEREO_UNCERTAINTY_ARRAY_UTILS_HPP

#include "opencv2/core.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

/** How every error message of the module describes a matrix: "3x3 CV_64F", "1x5 CV_32FC2", "an empty matrix". */
String describeMat(const Mat& m);

/** Converts an array of points to an N x dims CV_64F matrix (continuous). Accepts N x dims 1-channel,
N x 1 / 1 x N dims-channel (e.g. vector<Point3d>), of depth CV_32F or CV_64F; an empty input gives 0 rows.
Throws StsBadSize naming `what` otherwise. */
Mat toPointMatrix(InputArray points, int dims, const char* what);

/** Throws StsBadArg "<what> must be finite, entry (i,j) is nan" at the first NaN or infinite entry of a CV_64F
matrix (the points of toPointMatrix(), say). */
void checkFinite(const Mat& m, const char* what);

/** Converts a 1-channel vector (row, column, or vector<double>) to an n x 1 CV_64F matrix; throws StsBadSize
naming `what` when it is not a vector. */
Mat toColumnVector(InputArray v, const char* what);

/** Checks that A is an n x n finite symmetric positive semi-definite matrix (positive definite if `definite`),
converting it to CV_64F. Scale-invariant (entries may mix px^2, rad^2, mm^2): a diagonal >= 0 (> 0), symmetry
to 1e-9 of sqrt(a_ii a_jj), and a correlation matrix whose smallest eigenvalue is >= -1e-12 n (> 1e-12 n). Throws StsBadArg naming `what`, the expectation and what was
received. */
Mat checkCovariance(InputArray A, int n, const char* what, bool definite);

/** The image-point covariance Sigma_p of one world point seen in `numViews` views, 2N x 2N CV_64F, from any
of the accepted forms: empty (identity), 1x1 (sigma_p^2 I), 2N x 2 (per-view 2x2 blocks stacked, views
independent) or 2N x 2N. Checked symmetric positive definite; errors name `what`. */
Mat expandImagePointCov(InputArray cov, int numViews, const char* what);

/** W = L^-1 for a symmetric positive definite S = L L^T (Cholesky, L lower triangular), so that
|W e|^2 = e^T S^-1 e. S must already be checked positive definite. */
Mat whitener(const Mat& S);

/** A square root L of a symmetric positive semi-definite S (L L^T = S): the lower Cholesky factor of the
block of components with non-zero variance, embedded with zero rows and columns for the components of zero
variance. If that block is only semi-definite (perfect correlation), the Cholesky factor of the block plus
1e-12 of its diagonal (continuous with the nearly singular case); only if that fails too, the symmetric
square root from its eigen-decomposition. */
Mat squareRoot(const Mat& S);

/** The two-camera free functions' imagePoints1 and imagePoints2 (N points each, any toPointMatrix() form) as
one N x 4 CV_64F matrix of stacked image points (u1, v1, u2, v2); throws StsBadSize naming them when their
counts differ. */
Mat stackStereoImagePoints(InputArray imagePoints1, InputArray imagePoints2);

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_ARRAY_UTILS_HPP

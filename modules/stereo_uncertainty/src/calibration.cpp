// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// calibrateStereoRig(): OpenCV's calibration as the start, one joint bundle adjustment, outlier rejection, the
// calibration covariance (analytic and jackknife), sigma_p and per-view diagnostics.
#include "precomp.hpp"

#include <numeric>

#include "array_utils.hpp"
#include "calibration_problem.hpp"

namespace cv {
namespace stereo_uncertainty {

namespace {

using detail::RigParameterization;
using detail::StereoBundle;
using detail::StereoObservations;

//! A view whose pose-fit RMS exceeds this times the median over the views is flagged as suspect.
const double kSuspectRmsRatio = 1.3;
//! A view with more than this fraction of its observations left out as outliers is flagged as suspect.
const double kSuspectOutlierFraction = 0.1;
//! Views from which CALIB_COVARIANCE_AUTO chooses the jackknife.
const int kJackknifeMinViews = 8;
//! Rounds of outlier rejection (each re-solves the bundle adjustment).
const int kMaxOutlierRounds = 5;
/** A trial step of Levenberg-Marquardt that leaves the valid region (a focal length <= 0, a point behind a
camera) gets this residual per entry (px), far above any real one, so that the step is rejected and the
damping increased instead of the solver stopping. */
const double kInvalidResidual = 1e6;

const int kSupportedFlags = CALIB_FIX_INTRINSIC | CALIB_USE_INTRINSIC_GUESS | CALIB_USE_EXTRINSIC_GUESS |
    CALIB_FIX_PRINCIPAL_POINT | CALIB_FIX_FOCAL_LENGTH | CALIB_FIX_ASPECT_RATIO | CALIB_SAME_FOCAL_LENGTH |
    CALIB_ZERO_TANGENT_DIST | CALIB_FIX_TANGENT_DIST | CALIB_FIX_K1 | CALIB_FIX_K2 | CALIB_FIX_K3 | CALIB_FIX_K4 |
    CALIB_FIX_K5 | CALIB_FIX_K6 | CALIB_RATIONAL_MODEL | CALIB_THIN_PRISM_MODEL | CALIB_FIX_S1_S2_S3_S4 |
    CALIB_TILTED_MODEL | CALIB_FIX_TAUX_TAUY;
//! The flags that mean something to cv::calibrateCamera (the per-camera start).
const int kCameraFlags = kSupportedFlags & ~(CALIB_FIX_INTRINSIC | CALIB_USE_INTRINSIC_GUESS |
                                             CALIB_USE_EXTRINSIC_GUESS | CALIB_SAME_FOCAL_LENGTH);

//! cv::LMSolver's callback: theta = scale .* x, so that its absolute step tolerance is relative to each scale.
class BundleCallback CV_FINAL : public LMSolver::Callback
{
public:
    BundleCallback(const StereoBundle& bundle, const Mat& scale) : bundle_(bundle), scale_(scale) {}

    bool compute(InputArray x, OutputArray err, OutputArray J) const CV_OVERRIDE
    {
        const Mat theta = x.getMat().mul(scale_);
        Mat r, Jt;
        if (!bundle_.evaluate(theta, r, J.needed() ? &Jt : 0))
        {
            if (J.needed())
                return false;  // only trial points get here, and only accepted points need J
            r = Mat(bundle_.numResiduals(), 1, CV_64F, Scalar(kInvalidResidual));
        }
        r.copyTo(err);
        if (J.needed())
        {
            for (int j = 0; j < Jt.cols; ++j)
                Jt.col(j) *= scale_.at<double>(j);
            Jt.copyTo(J);
        }
        return true;
    }

private:
    const StereoBundle& bundle_;
    Mat scale_;
};

/** Minimizes the bundle's sum of squared residuals from theta (updated). The scale of parameter j is
1 / |column j of J| at the start: a unit step changes the residuals by about 1 px in norm. Returns the
iterations; throws StsNoConv when the start is not valid. */
int solveBundle(const StereoBundle& bundle, Mat& theta, const TermCriteria& criteria)
{
    Mat r, J;
    if (!bundle.evaluate(theta, r, &J))
        CV_Error(Error::StsNoConv, "calibrateStereoRig: the start of the bundle adjustment is not valid "
                                   "(a board point behind a camera)");
    Mat scale(J.cols, 1, CV_64F);
    for (int j = 0; j < J.cols; ++j)
    {
        const double n = cv::norm(J.col(j));
        scale.at<double>(j) = n > 0 ? 1. / n : 1.;
    }
    const int maxIters = (criteria.type & TermCriteria::COUNT) ? criteria.maxCount : 200;
    const double eps = (criteria.type & TermCriteria::EPS) ? criteria.epsilon : 1e-10;
    Mat x = theta / scale;
    const int iters = LMSolver::create(makePtr<BundleCallback>(bundle, scale), maxIters, eps)->run(x);
    if (iters == -1)
        CV_Error(Error::StsNoConv, "calibrateStereoRig: the bundle adjustment failed (the cost became undefined)");
    theta = x.mul(scale);
    return std::abs(iters);
}

//! Per view and camera, the rows of each corner's residual in the bundle's layout (-1 when not used).
std::vector<int> residualRows(const StereoObservations& obs, const std::vector<int>& views)
{
    const int n = obs.numCorners();
    std::vector<int> rows(obs.numViews() * 2 * n, -1);
    int row = 0;
    for (int v : views)
        for (int cam = 0; cam < 2; ++cam)
            for (int c = 0; c < n; ++c)
                if (obs.isUsed(v, cam, c))
                {
                    rows[(v * 2 + cam) * n + c] = row;
                    row += 2;
                }
    return rows;
}

/** (J^T J)^-1 of the bundle, through the eigen-decomposition of its unit-diagonal scaling; StsNoConv when the
normal matrix is singular (a parameter the views do not determine). */
Mat inverseNormalMatrix(const Mat& J)
{
    Mat A;
    mulTransposed(J, A, true);
    const int p = A.rows;
    Eigen::VectorXd d(p);
    for (int j = 0; j < p; ++j)
        d[j] = A.at<double>(j, j) > 0 ? 1. / std::sqrt(A.at<double>(j, j)) : 0.;
    Eigen::MatrixXd As(p, p);
    for (int i = 0; i < p; ++i)
        for (int j = 0; j < p; ++j)
            As(i, j) = d[i] * A.at<double>(i, j) * d[j];
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(As);
    const Eigen::VectorXd ev = es.eigenvalues();
    // Relative eigenvalues below 1e-12 mean a direction the data determine to less than ~1e-6 of the others.
    if (!(ev.minCoeff() > 1e-12 * ev.maxCoeff()))
        CV_Error(Error::StsNoConv, format("calibrateStereoRig: the views do not determine the parameters (the "
                                          "normal matrix is singular, reciprocal condition %.2g): use more, and "
                                          "more varied, board poses, or fix parameters with the flags",
                                          ev.minCoeff() / ev.maxCoeff()));
    const Eigen::MatrixXd inv = es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
    Mat out(p, p, CV_64F);
    for (int i = 0; i < p; ++i)
        for (int j = 0; j < p; ++j)
            out.at<double>(i, j) = d[i] * inv(i, j) * d[j];
    return out;
}

//! One view's points of an InputArrayOfArrays as doubles, checked.
template <class P>
std::vector<P> viewPoints(InputArrayOfArrays arrays, int view, int dims, const char* name)
{
    const std::string what = format("%s[%d]", name, view);
    const Mat m = detail::toPointMatrix(arrays.getMat(view), dims, what.c_str());
    std::vector<P> out(m.rows);
    for (int i = 0; i < m.rows; ++i)
        for (int j = 0; j < dims; ++j)
        {
            const double x = m.at<double>(i, j);
            if (!std::isfinite(x))
                CV_Error(Error::StsBadArg, format("%s: point %d is not finite", what.c_str(), i));
            out[i][j] = x;
        }
    return out;
}

int numArrays(InputArrayOfArrays a) { return a.empty() ? 0 : (int)a.total(); }

Mat asMatrix(InputArray a) { return a.empty() ? Mat() : a.getMat(); }

}  // namespace

void computeStereoReprojectionResiduals(const Ptr<PinholeRigModel>& rig, InputArrayOfArrays objectPoints,
                                        InputArrayOfArrays imagePoints1, InputArrayOfArrays imagePoints2,
                                        const std::vector<Vec3d>& rvecs, const std::vector<Vec3d>& tvecs,
                                        OutputArray residuals, OutputArray jacobian)
{
    if (!rig || rig->numViews() != 2)
        CV_Error(Error::StsBadArg, "rig must be a two-view PinholeRigModel");
    const int N = numArrays(objectPoints);
    if (numArrays(imagePoints1) != N || numArrays(imagePoints2) != N || (int)rvecs.size() != N || (int)tvecs.size() != N)
        CV_Error(Error::StsBadSize, format("objectPoints, imagePoints1, imagePoints2, rvecs and tvecs must have one "
                                           "entry per view, got %d, %d, %d, %d, %d", N, numArrays(imagePoints1),
                                           numArrays(imagePoints2), (int)rvecs.size(), (int)tvecs.size()));
    StereoObservations obs;
    for (int v = 0; v < N; ++v)
    {
        obs.objectPoints.push_back(viewPoints<Vec3d>(objectPoints, v, 3, "objectPoints"));
        obs.image[0].push_back(viewPoints<Vec2d>(imagePoints1, v, 2, "imagePoints1"));
        obs.image[1].push_back(viewPoints<Vec2d>(imagePoints2, v, 2, "imagePoints2"));
        const size_t n = obs.objectPoints[0].size();
        if (obs.objectPoints[v].size() != n || obs.image[0][v].size() != n || obs.image[1][v].size() != n)
            CV_Error(Error::StsBadSize, format("view %d: objectPoints, imagePoints1 and imagePoints2 must all have %d "
                                               "points, got %d, %d, %d", v, (int)n, (int)obs.objectPoints[v].size(),
                                               (int)obs.image[0][v].size(), (int)obs.image[1][v].size()));
    }
    for (int v = 0; v < N; ++v)
        if (!checkRange(rvecs[v]) || !checkRange(tvecs[v]))
            CV_Error(Error::StsBadArg, format("%s[%d] must be finite", checkRange(rvecs[v]) ? "tvecs" : "rvecs", v));
    obs.used = Mat(N, 2 * obs.numCorners(), CV_8U, Scalar(1));
    std::vector<int> views(N);
    std::iota(views.begin(), views.end(), 0);
    const StereoBundle bundle(obs, *rig, RigParameterization::identity(*rig), views);
    Mat r, J;
    if (!bundle.evaluate(bundle.pack(*rig, rvecs, tvecs), r, jacobian.needed() ? &J : 0))
        CV_Error(Error::StsBadArg, "rvecs, tvecs: a board point is behind a camera");
    r.copyTo(residuals);
    if (jacobian.needed())
        J.copyTo(jacobian);
}

StereoRigCalibration calibrateStereoRig(InputArrayOfArrays objectPoints, InputArrayOfArrays imagePoints1,
                                        InputArrayOfArrays imagePoints2, InputOutputArray cameraMatrix1,
                                        InputOutputArray distCoeffs1, InputOutputArray cameraMatrix2,
                                        InputOutputArray distCoeffs2, Size imageSize, InputOutputArray R,
                                        InputOutputArray T, int flags, TermCriteria criteria, int covarianceMethod,
                                        double outlierThreshold)
{
    // ---- arguments ------------------------------------------------------------------------------------
    if (flags & ~kSupportedFlags)
        CV_Error(Error::StsBadArg, format("flags: unsupported bits 0x%x (see calibrateStereoRig's documentation)",
                                          flags & ~kSupportedFlags));
    if (covarianceMethod != CALIB_COVARIANCE_AUTO && covarianceMethod != CALIB_COVARIANCE_ANALYTIC &&
        covarianceMethod != CALIB_COVARIANCE_JACKKNIFE)
        CV_Error(Error::StsBadArg, format("covarianceMethod must be a CalibrationCovarianceMethod, got %d", covarianceMethod));
    if (!std::isfinite(outlierThreshold))
        CV_Error(Error::StsBadArg, "outlierThreshold must be finite");
    if (imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error(Error::StsBadArg, format("imageSize must be positive, got %dx%d", imageSize.width, imageSize.height));
    const int N = numArrays(objectPoints);
    if (numArrays(imagePoints1) != N || numArrays(imagePoints2) != N)
        CV_Error(Error::StsBadSize, format("objectPoints, imagePoints1 and imagePoints2 must have one entry per view, "
                                           "got %d, %d, %d", N, numArrays(imagePoints1), numArrays(imagePoints2)));
    if (N < 3)
        CV_Error(Error::StsBadSize, format("objectPoints: calibrateStereoRig needs at least 3 views, got %d", N));

    StereoObservations obs;
    std::vector<std::vector<Point3f>> obj32(N);
    std::vector<std::vector<Point2f>> img32[2];
    img32[0].resize(N);
    img32[1].resize(N);
    for (int v = 0; v < N; ++v)
    {
        obs.objectPoints.push_back(viewPoints<Vec3d>(objectPoints, v, 3, "objectPoints"));
        obs.image[0].push_back(viewPoints<Vec2d>(imagePoints1, v, 2, "imagePoints1"));
        obs.image[1].push_back(viewPoints<Vec2d>(imagePoints2, v, 2, "imagePoints2"));
        const int n = (int)obs.objectPoints[0].size();
        if (n < 4)
            CV_Error(Error::StsBadSize, format("objectPoints[0]: at least 4 points per view, got %d", n));
        if ((int)obs.objectPoints[v].size() != n || (int)obs.image[0][v].size() != n || (int)obs.image[1][v].size() != n)
            CV_Error(Error::StsBadSize, format("view %d: objectPoints, imagePoints1 and imagePoints2 must all have %d "
                                               "points (the same board in every view), got %d, %d, %d", v, n,
                                               (int)obs.objectPoints[v].size(), (int)obs.image[0][v].size(),
                                               (int)obs.image[1][v].size()));
        for (int c = 0; c < n; ++c)
        {
            const Vec3d& X = obs.objectPoints[v][c];
            obj32[v].emplace_back((float)X[0], (float)X[1], (float)X[2]);
            for (int cam = 0; cam < 2; ++cam)
                img32[cam][v].emplace_back((float)obs.image[cam][v][c][0], (float)obs.image[cam][v][c][1]);
        }
    }
    const int n = obs.numCorners();

    // ---- start: OpenCV's calibration --------------------------------------------------------------------
    StereoRigCalibration out;
    Mat K[2] = {asMatrix(cameraMatrix1).clone(), asMatrix(cameraMatrix2).clone()};
    Mat D[2] = {asMatrix(distCoeffs1).clone(), asMatrix(distCoeffs2).clone()};
    const bool givenIntrinsics = (flags & (CALIB_USE_INTRINSIC_GUESS | CALIB_FIX_INTRINSIC)) != 0;
    for (int cam = 0; cam < 2; ++cam)
    {
        const char* name = cam == 0 ? "cameraMatrix1" : "cameraMatrix2";
        if (givenIntrinsics && K[cam].empty())
            CV_Error(Error::StsBadArg, format("%s must be given with CALIB_USE_INTRINSIC_GUESS or CALIB_FIX_INTRINSIC", name));
        if (!K[cam].empty() && (K[cam].rows != 3 || K[cam].cols != 3 || K[cam].channels() != 1))
            CV_Error(Error::StsBadSize, format("%s must be 3x3, got %dx%d", name, K[cam].rows, K[cam].cols));
        if (!K[cam].empty())
            K[cam].convertTo(K[cam], CV_64F);
        if (!D[cam].empty())
            D[cam].convertTo(D[cam], CV_64F);
    }
    if (!givenIntrinsics)
    {
        out.opencvStdDeviationsIntrinsics = Mat::zeros(2, 18, CV_64F);
        for (int cam = 0; cam < 2; ++cam)
        {
            if (K[cam].empty())
                K[cam] = Mat::eye(3, 3, CV_64F);  // only its aspect ratio is used (CALIB_FIX_ASPECT_RATIO)
            Mat sd;
            std::vector<Mat> rv, tv;
            calibrateCamera(obj32, img32[cam], imageSize, K[cam], D[cam], rv, tv, sd, noArray(), noArray(),
                                    flags & kCameraFlags);
            sd.reshape(1, 1).copyTo(out.opencvStdDeviationsIntrinsics.row(cam));
        }
    }
    Mat Rs, Ts;
    if (flags & CALIB_USE_EXTRINSIC_GUESS)
    {
        Rs = asMatrix(R).clone();
        Ts = asMatrix(T).clone();
        if (Rs.empty() || Ts.empty())
            CV_Error(Error::StsBadArg, "R and T must be given with CALIB_USE_EXTRINSIC_GUESS");
    }
    else
    {
        const int stereoFlags = (flags & ~CALIB_USE_EXTRINSIC_GUESS) |
                                ((flags & CALIB_FIX_INTRINSIC) ? 0 : CALIB_USE_INTRINSIC_GUESS);
        stereoCalibrate(obj32, img32[0], img32[1], K[0], D[0], K[1], D[1], imageSize, Rs, Ts, noArray(), noArray(),
                        stereoFlags);
    }
    Ptr<PinholeRigModel> rig = PinholeRigModel::create(K[0], D[0], K[1], D[1], imageSize, Rs, Ts);
    std::vector<Vec3d> rvecs(N), tvecs(N);
    for (int v = 0; v < N; ++v)
        solvePnP(obj32[v], img32[0][v], K[0], D[0], rvecs[v], tvecs[v]);

    // ---- joint bundle adjustment with outlier rejection ----------------------------------------------------
    const RigParameterization param = RigParameterization::fromFlags(*rig, flags);
    std::vector<int> all(N);
    std::iota(all.begin(), all.end(), 0);
    obs.used = Mat(N, 2 * n, CV_8U, Scalar(1));
    Mat theta, r, J;
    double s2 = 0;
    int dof = 0;
    for (int round = 0;; ++round)
    {
        const StereoBundle bundle(obs, *rig, param, all);
        dof = bundle.numResiduals() - bundle.numParams();
        if (dof <= 0)
            CV_Error(Error::StsBadSize, format("objectPoints: %d residuals for %d parameters: too few points",
                                               bundle.numResiduals(), bundle.numParams()));
        theta = bundle.pack(*rig, rvecs, tvecs);
        out.iterations = solveBundle(bundle, theta, criteria);
        rig = bundle.unpack(theta, rvecs, tvecs);
        CV_Assert(bundle.evaluate(theta, r, &J));
        s2 = r.dot(r) / dof;
        if (outlierThreshold <= 0 || round == kMaxOutlierRounds)
            break;
        const std::vector<int> rows = residualRows(obs, all);
        const double limit2 = outlierThreshold * outlierThreshold * s2;
        int removed = 0;
        for (int i = 0; i < N * 2 * n; ++i)
            if (rows[i] >= 0)
            {
                const double* e = r.ptr<double>(rows[i]);
                if (e[0] * e[0] + e[1] * e[1] > limit2)
                {
                    obs.used.at<uchar>(i / (2 * n), i % (2 * n)) = 0;
                    ++removed;
                }
            }
        if (removed == 0)
            break;
    }
    const StereoBundle bundle(obs, *rig, param, all);
    const int nf = param.numFree();
    out.residualSigma = std::sqrt(s2);
    out.degreesOfFreedom = dof;
    out.rms = std::sqrt(r.dot(r) / (r.rows / 2));

    // ---- analytic covariance ------------------------------------------------------------------------------
    const Mat Ainv = inverseNormalMatrix(J);
    const Mat G = param.jacobian();
    out.paramCovarianceAnalytic = G * (s2 * Ainv(Rect(0, 0, nf, nf))) * G.t();

    // ---- jackknife ------------------------------------------------------------------------------------------
    out.covarianceMethod = covarianceMethod == CALIB_COVARIANCE_AUTO
                               ? (N >= kJackknifeMinViews ? CALIB_COVARIANCE_JACKKNIFE : CALIB_COVARIANCE_ANALYTIC)
                               : covarianceMethod;
    if (out.covarianceMethod == CALIB_COVARIANCE_JACKKNIFE)
    {
        Mat thetaDeleted(N, nf, CV_64F);
        parallel_for_(Range(0, N), [&](const Range& range) {
            for (int i = range.start; i < range.end; ++i)
            {
                std::vector<int> views;
                for (int v = 0; v < N; ++v)
                    if (v != i)
                        views.push_back(v);
                const StereoBundle deleted(obs, *rig, param, views);
                Mat th = deleted.pack(*rig, rvecs, tvecs);
                solveBundle(deleted, th, criteria);
                Mat(th.rowRange(0, nf).t()).copyTo(thetaDeleted.row(i));
            }
        });
        Mat mean;
        reduce(thetaDeleted, mean, 0, REDUCE_AVG);
        Mat dev = thetaDeleted - repeat(mean, N, 1);
        const Mat cov = dev.t() * dev * ((N - 1.) / N);
        out.paramCovarianceJackknife = G * cov * G.t();
    }
    out.paramCovariance = out.covarianceMethod == CALIB_COVARIANCE_JACKKNIFE ? out.paramCovarianceJackknife
                                                                              : out.paramCovarianceAnalytic;

    // ---- sigma_p from the difference of the two images' residuals -------------------------------------------
    {
        const std::vector<int> rows = residualRows(obs, all);
        Mat B(0, J.cols, CV_64F);
        double sumD2 = 0, sumLR = 0, sumL2 = 0, sumR2 = 0;
        int both = 0;
        for (int v = 0; v < N; ++v)
            for (int c = 0; c < n; ++c)
            {
                const int rl = rows[(v * 2) * n + c], rr = rows[(v * 2 + 1) * n + c];
                if (rl < 0 || rr < 0)
                    continue;
                ++both;
                for (int j = 0; j < 2; ++j)
                {
                    const double a = r.at<double>(rl + j), b = r.at<double>(rr + j);
                    sumD2 += (a - b) * (a - b);
                    sumLR += a * b;
                    sumL2 += a * a;
                    sumR2 += b * b;
                    B.push_back(Mat(J.row(rl + j) - J.row(rr + j)));
                }
            }
        // E sum |d|^2 = sigma^2 tr(D (I - H) D^T) = sigma^2 (4 * both - tr(A^-1 B^T B)), B = D J.
        Mat BtB;
        mulTransposed(B, BtB, true);
        const double twoDof = 4. * both - trace(Ainv * BtB)[0];
        out.imagePointSigmaDof = twoDof / 2;
        out.imagePointSigma = twoDof > 0 ? std::sqrt(sumD2 / twoDof) : 0.;
        out.leftRightCorrelation = sumL2 > 0 && sumR2 > 0 ? sumLR / std::sqrt(sumL2 * sumR2) : 0.;
    }

    // ---- per-view diagnostics -------------------------------------------------------------------------------
    {
        StereoObservations everything = obs;
        everything.used = Mat(N, 2 * n, CV_8U, Scalar(1));
        const StereoBundle full(everything, *rig, param, all);
        Mat rAll;
        CV_Assert(full.evaluate(full.pack(*rig, rvecs, tvecs), rAll, 0));
        const std::vector<int> rowsAll = residualRows(everything, all);
        out.perViewErrors = Mat::zeros(N, 2, CV_64F);
        out.poseFitRms = Mat::zeros(N, 1, CV_64F);
        out.numOutliers.assign(N, 0);
        out.outlierMask = Mat(N, 2 * n, CV_8U);
        for (int v = 0; v < N; ++v)
        {
            double sumUsed[2] = {0, 0};
            int cntUsed[2] = {0, 0};
            for (int cam = 0; cam < 2; ++cam)
                for (int c = 0; c < n; ++c)
                {
                    const double* e = rAll.ptr<double>(rowsAll[(v * 2 + cam) * n + c]);
                    const double e2 = e[0] * e[0] + e[1] * e[1];
                    const bool used = obs.isUsed(v, cam, c);
                    out.outlierMask.at<uchar>(v, cam * n + c) = used ? 0 : 1;
                    if (used)
                    {
                        sumUsed[cam] += e2;
                        ++cntUsed[cam];
                    }
                    else
                        ++out.numOutliers[v];
                }
            for (int cam = 0; cam < 2; ++cam)
                out.perViewErrors.at<double>(v, cam) = cntUsed[cam] ? std::sqrt(sumUsed[cam] / cntUsed[cam]) : 0.;
            out.poseFitRms.at<double>(v) =
                cntUsed[0] + cntUsed[1] ? std::sqrt((sumUsed[0] + sumUsed[1]) / (cntUsed[0] + cntUsed[1])) : 0.;
        }
        std::vector<double> sorted(out.poseFitRms.begin<double>(), out.poseFitRms.end<double>());
        std::sort(sorted.begin(), sorted.end());
        const double median = N % 2 ? sorted[N / 2] : 0.5 * (sorted[N / 2 - 1] + sorted[N / 2]);
        out.suspect.assign(N, 0);
        for (int v = 0; v < N; ++v)
            out.suspect[v] = out.poseFitRms.at<double>(v) > kSuspectRmsRatio * median ||
                             out.numOutliers[v] > kSuspectOutlierFraction * 2 * n;
    }

    // ---- outputs ----------------------------------------------------------------------------------------------
    out.rig = rig;
    out.rvecs = rvecs;
    out.tvecs = tvecs;
    rig->cameraMatrix(0).copyTo(cameraMatrix1);
    rig->distCoeffs(0).copyTo(distCoeffs1);
    rig->cameraMatrix(1).copyTo(cameraMatrix2);
    rig->distCoeffs(1).copyTo(distCoeffs2);
    Mat R2, t2;
    rig->getPose(1, R2, t2);
    R2.copyTo(R);
    t2.copyTo(T);
    return out;
}

}  // namespace stereo_uncertainty
}  // namespace cv

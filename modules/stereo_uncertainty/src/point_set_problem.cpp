// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "point_set_problem.hpp"
#include "triangulation_solver.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

// ---- inputs -------------------------------------------------------------------------------------------

//! Sigma_p of M stacked points from the per-point forms (block-diagonal) or a full 2NM x 2NM matrix.
static Mat stackedImagePointCov(const Mat& cov, int N, int M)
{
    const int n = 2 * N * M;
    if (M > 1 && cov.rows == n && cov.cols == n)
        return checkCovariance(cov, n, "errors.imagePointCov", true);
    const Mat block = expandImagePointCov(cov, N, "errors.imagePointCov");
    if (M == 1)
        return block;  // a new matrix (expandImagePointCov() converts or builds it)
    Mat full = Mat::zeros(n, n, CV_64F);
    for (int j = 0; j < M; ++j)
        block.copyTo(full(Rect(2 * N * j, 2 * N * j, 2 * N, 2 * N)));
    return full;
}

static Mat stackedImagePointBias(const Mat& bias, int N, int M)
{
    const int n = 2 * N * M;
    if (bias.empty())
        return Mat::zeros(n, 1, CV_64F);
    const Mat b = toColumnVector(bias, "errors.imagePointBias");
    if (b.rows != 2 * N && b.rows != n)
        CV_Error(Error::StsBadSize, format("errors.imagePointBias must have %d (per point) or %d values, got %d", 2 * N, n, b.rows));
    for (int i = 0; i < b.rows; ++i)
        if (!std::isfinite(b.at<double>(i)))
            CV_Error(Error::StsBadArg, format("errors.imagePointBias must be finite, entry %d is %g", i, b.at<double>(i)));
    return b.rows == n ? b : repeat(b, M, 1);
}

//! errors.imagePointCov, or the triangulator's when it is empty (InputErrors::imagePointCov).
static Mat imagePointCovOf(const Triangulator& tri, const InputErrors& errors)
{
    return errors.imagePointCov.empty() ? tri.getImagePointCov() : errors.imagePointCov;
}

/** errors.paramCov checked (checkCovariance()) and the square root of its active block, for the last Sigma_k
seen by this thread: the propagators see the same Sigma_k call after call and batch row after batch row, and
checking a 24 x 24 Sigma_k and taking its square root was ~10^5 instructions of a UT call with calibration error
(an eighth of it). A hit is the same matrix bit for bit (type, size, every byte of every value), so it gets
the results computed from it. The Mats handed out are never written (the problem only reads them). */
struct ParamCovCache
{
    Mat given;       //!< a copy of the errors.paramCov the entry is of
    Mat checked;     //!< checkCovariance() of it
    Mat sqrtActive;  //!< squareRoot() of its active block; empty until the first problem with it asks
};

static ParamCovCache& paramCovCache()
{
    static thread_local ParamCovCache cache;
    return cache;
}

static bool sameBits(const Mat& a, const Mat& b)
{
    if (a.type() != b.type() || a.dims != 2 || b.dims != 2 || a.size() != b.size())
        return false;
    const size_t rowBytes = a.cols * a.elemSize();
    for (int i = 0; i < a.rows; ++i)
        if (std::memcmp(a.ptr(i), b.ptr(i), rowBytes) != 0)
            return false;
    return true;
}

//! checkCovariance(paramCov, np, "errors.paramCov", false), through the thread's ParamCovCache.
static Mat checkedParamCov(const Mat& paramCov, int np)
{
    ParamCovCache& cache = paramCovCache();
    // The check is also of the size against the model's np: the same bytes seen with a model of another size
    // are checked again (and rejected), not taken from the entry.
    if (paramCov.rows != np || paramCov.cols != np || !sameBits(cache.given, paramCov))
    {
        const Mat checked = checkCovariance(paramCov, np, "errors.paramCov", false);  // throws before the entry changes
        cache.given = paramCov.clone();
        cache.checked = checked;
        cache.sqrtActive.release();
    }
    return cache.checked;
}

void PointSetProblem::validate(const Triangulator& tri, int numPoints, const InputErrors& errors)
{
    Mat covP, biasP, covK;
    validate(tri, numPoints, errors, covP, biasP, covK);
}

void PointSetProblem::validate(const Triangulator& tri, int numPoints, const InputErrors& errors, Mat& covP,
                               Mat& biasP, Mat& covK)
{
    const int N = tri.getModel()->numViews(), np = tri.getModel()->numParams();
    // An empty errors.imagePointCov is the triangulator's, checked by Triangulator::create().
    const TriangulatorInternals t = triangulatorInternals(tri);
    if (errors.imagePointCov.empty() && t.imagePointCov && numPoints == 1)
        covP = *t.imagePointCov;
    else
        covP = stackedImagePointCov(imagePointCovOf(tri, errors), N, numPoints);
    biasP = stackedImagePointBias(errors.imagePointBias, N, numPoints);
    covK = errors.paramCov.empty() ? Mat() : checkedParamCov(errors.paramCov, np);
    if (!errors.paramBias.empty())
    {
        const Mat b = toColumnVector(errors.paramBias, "errors.paramBias");
        if (b.rows != np)
            CV_Error(Error::StsBadSize, format("errors.paramBias must have numParams() = %d values, got %d", np, b.rows));
        for (int i = 0; i < np; ++i)
            if (!std::isfinite(b.at<double>(i)))
                CV_Error(Error::StsBadArg, format("errors.paramBias must be finite, entry %d is %g", i, b.at<double>(i)));
    }
}

PointSetProblem::PointSetProblem(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                 const InputErrors& errors)
    : tri_(triangulator)
{
    if (!triangulator)
        CV_Error(Error::StsNullPtr, "triangulator must not be null");
    model_ = triangulator->getModel();
    N_ = model_->numViews();
    np_ = model_->numParams();
    const Mat P = toPointMatrix(imagePoints, 2 * N_, "imagePoints");
    M_ = P.rows;
    if (M_ < 1)
        CV_Error(Error::StsBadSize, "imagePoints must hold at least one point");
    for (int i = 0; i < M_; ++i)
        for (int c = 0; c < 2 * N_; ++c)
            if (!std::isfinite(P.at<double>(i, c)))
                CV_Error(Error::StsBadArg, format("imagePoints must be finite, entry (%d,%d) is %g", i, c, P.at<double>(i, c)));
    validate(*triangulator, M_, errors, covP_, biasP_, covK_);
    pBar_ = P.reshape(1, 2 * N_ * M_).clone();
    meanP_ = pBar_ + biasP_;
    // One point with the triangulator's own Sigma_p (the usual call): its square root is the triangulator's.
    const TriangulatorInternals t = triangulatorInternals(*triangulator);
    const bool triangulatorCov = t.imagePointCov && covP_.size() == t.imagePointCov->size() &&
                                 std::equal(covP_.begin<double>(), covP_.end<double>(), t.imagePointCov->begin<double>());
    sqrtCovP_ = triangulatorCov ? *t.sqrtImagePointCov : squareRoot(covP_);

    Mat k0;
    model_->getParams(k0);
    biasK_ = errors.paramBias.empty() ? Mat::zeros(np_, 1, CV_64F) : toColumnVector(errors.paramBias, "errors.paramBias");
    kMean_ = k0 + biasK_;
    const bool biasedK = std::any_of(biasK_.ptr<double>(), biasK_.ptr<double>() + np_, [](double b) { return b != 0; });
    hasK_ = !errors.paramCov.empty() || biasedK;
    if (covK_.empty() && hasK_)
        covK_ = Mat::zeros(np_, np_, CV_64F);
    for (int i = 0; i < covK_.rows; ++i)
        if (covK_.at<double>(i, i) > 0)
            active_.push_back(i);
    const int mk = (int)active_.size();
    meanKActive_.create(mk, 1, CV_64F);
    for (int a = 0; a < mk; ++a)
        meanKActive_.at<double>(a) = kMean_.at<double>(active_[a]);
    // The square root of the active block: the thread's cached one when covK_ is the cache's checked matrix.
    ParamCovCache& cache = paramCovCache();
    const bool cached = mk > 0 && covK_.data == cache.checked.data;
    if (cached && !cache.sqrtActive.empty())
        sqrtCovK_ = cache.sqrtActive;
    else if (mk > 0)
    {
        Mat covKActive(mk, mk, CV_64F);
        for (int a = 0; a < mk; ++a)
            for (int b = 0; b < mk; ++b)
                covKActive.at<double>(a, b) = covK_.at<double>(active_[a], active_[b]);
        sqrtCovK_ = squareRoot(covKActive);
        if (cached)
            cache.sqrtActive = sqrtCovK_;
    }
    else
        sqrtCovK_ = Mat(0, 0, CV_64F);

    cost_ = tri_->getCost();
    whiten_ = t.whiten ? *t.whiten : detail::whitener(tri_->getImagePointCov());
    diagonalWhitener_ = isDiagonalWhitener(whiten_);
    triSettings_ = solverSettings(tri_->getParams());
    meanModel_ = biasedK ? model_->withParams(kMean_) : model_;

    // The nominal estimate T(p-bar, k-bar): the linearization point.
    nominal_.create(M_, 3, CV_64F);
    for (int j = 0; j < M_ && status_ == STATUS_OK; ++j)
    {
        Vec3d x;
        status_ = tri_->triangulatePoint(pBar_.ptr<double>() + 2 * N_ * j, x);
        for (int a = 0; a < 3; ++a)
            nominal_.at<double>(j, a) = x[a];
    }
}

// ---- the algorithm T as a black box -------------------------------------------------------------------

PointSetProblem::CalibrationSample::CalibrationSample(const PointSetProblem& problem) : prob_(problem)
{
    if (problem.active_.empty())
        return;  // nothing is drawn: evaluate() never asks (no copy of the model per thread and call)
    k_.assign(problem.kMean_.ptr<double>(), problem.kMean_.ptr<double>() + problem.np_);
    if (const InPlaceParams* m = dynamic_cast<const InPlaceParams*>(problem.model_.get()))
    {
        model_ = m->copyForUpdates();
        inPlace_ = dynamic_cast<InPlaceParams*>(model_.get());
    }
}

const ImageFormationModel* PointSetProblem::CalibrationSample::at(const double* kActive)
{
    for (size_t a = 0; a < prob_.active_.size(); ++a)
        k_[prob_.active_[a]] = kActive[a];
    if (inPlace_)
        return inPlace_->assignParams(k_.data()) ? model_.get() : 0;
    try
    {
        model_ = prob_.model_->withParams(Mat(k_));
    }
    catch (const cv::Exception&)
    {
        return 0;  // a drawn calibration that is not a valid model (e.g. a negative focal length)
    }
    return model_.get();
}

//! A linear start's sample whose whitened cost exceeds this (residuals beyond ~10 sigma) runs T as it is.
static const double kLinearStartMaxCost = 100;
//! ... or whose optimum is farther than this from its linear start (of 1 + |start|): beyond the linear regime.
static const double kLinearStartMaxMove = 1e-3;

PointSetProblem::LinearStart::LinearStart(const PointSetProblem& problem, bool enabled) : prob_(problem)
{
    if (!enabled || problem.status_ != STATUS_OK || problem.hasK_ || problem.cost_ != COST_REPROJECTION ||
        problem.triSettings_.solver != SOLVER_FIXED_SIZE)
        return;
    const BackprojectionDomain* domain = dynamic_cast<const BackprojectionDomain*>(problem.model_.get());
    Mat B;
    if (domain && linearizePointSet(problem, A_, B) == STATUS_OK)
        domain_ = domain;
}

bool PointSetProblem::LinearStart::triangulate(const ImageFormationModel& model, int j, const double* p, Vec3d& x,
                                               TriangulationProblem& tp) const
{
    const int n2 = 2 * prob_.N_;
    for (int i = 0; i < prob_.N_; ++i)
        if (!domain_->backprojectsCertainly(i, Vec2d(p[2 * i], p[2 * i + 1])))
            return false;
    // x0 = x_j + A_j (p - p-bar_j), A_j the j-th diagonal block of A.
    const double* pBar = prob_.pBar_.ptr<double>() + n2 * j;
    Vec3d x0;
    for (int a = 0; a < 3; ++a)
    {
        const double* row = A_.ptr<double>(3 * j + a) + n2 * j;
        double acc = prob_.nominal_.at<double>(j, a);
        for (int c = 0; c < n2; ++c)
            acc += row[c] * (p[c] - pBar[c]);
        x0[a] = acc;
    }
    return triangulateFromStart(model, *domain_, CostWeights(prob_.cost_, prob_.whiten_, prob_.diagonalWhitener_),
                                prob_.triSettings_, p, x0, kLinearStartMaxCost, kLinearStartMaxMove, x, tp);
}

int PointSetProblem::evaluate(const double* p, const double* kActive, double* y, CalibrationSample& sample,
                              const LinearStart* start) const
{
    const ImageFormationModel* model = meanModel_.get();
    if (!active_.empty() && !(model = sample.at(kActive)))
        return STATUS_INVALID_CALIBRATION;
    const bool linear = start && !start->empty();  // never with drawn calibrations (LinearStart is empty then)
    const CostWeights weights(cost_, whiten_, diagonalWhitener_);
    for (int j = 0; j < M_; ++j)
    {
        // T itself: from the linear start where it applies, else from the midpoint of the sample's rays (the
        // back-projections that T does anyway, its check of the image points, make that start free, and it is
        // closer to the optimum than the nominal estimate: 2.1 instead of 3.2 Gauss-Newton steps per sample at
        // 1 px on the paper rig).
        const double* pj = p + 2 * N_ * j;
        Vec3d x;
        if (!(linear && start->triangulate(*model, j, pj, x, sample.problem())))
        {
            const int st = triangulatePointWith(*model, weights, triSettings_, pj, x, 0, sample.problem());
            if (st != STATUS_OK)
                return st;
        }
        y[3 * j] = x[0];
        y[3 * j + 1] = x[1];
        y[3 * j + 2] = x[2];
    }
    return STATUS_OK;
}

// ---- the direct single-point paths ------------------------------------------------------------------

bool readFiniteVector(const Mat& m, int n, double* out)
{
    if (m.type() != CV_64FC1 || m.dims != 2 || (m.rows != 1 && m.cols != 1) || (int)m.total() != n ||
        !m.isContinuous())
        return false;
    const double* v = m.ptr<double>();
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(out[i] = v[i]))
            return false;
    return true;
}

bool readFiniteVector(InputArray a, int n, double* out)
{
    if (a.kind() == _InputArray::MAT)
        return readFiniteVector(*static_cast<const Mat*>(a.getObj()), n, out);
    return readFiniteVector(a.getMat(), n, out);
}

bool isTriangulatorCov(const Mat& given, const Mat& cov)
{
    if (given.empty())
        return true;
    const int n = cov.rows;
    if (given.type() != CV_64FC1 || given.dims != 2)
        return false;
    const bool scalar = given.rows == 1 && given.cols == 1, blocks = given.rows == n && given.cols == 2 && n != 2;
    if (!scalar && !blocks && !(given.rows == n && given.cols == n))
        return false;
    const double v = given.ptr<double>()[0];
    for (int i = 0; i < n; ++i)
    {
        const double* c = cov.ptr<double>(i);
        const double* g = given.ptr<double>(scalar ? 0 : i);
        for (int j = 0; j < n; ++j)
        {
            const double gij = scalar ? (i == j ? v : 0.) : blocks ? (i / 2 == j / 2 ? g[j % 2] : 0.) : g[j];
            if (!(gij == c[j]))
                return false;
        }
    }
    return true;
}

void checkPropagationOptions(const PropagationOptions& options)
{
    const double P = options.probability;
    if (!(P == 0 || (P > 0 && P < 1)))
        CV_Error(Error::StsOutOfRange, format("options.probability must be 0 (the propagator's own) or in (0, 1), got %g", P));
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

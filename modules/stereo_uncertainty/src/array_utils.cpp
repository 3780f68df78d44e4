// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "precomp.hpp"
#include "array_utils.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

String describeMat(const Mat& m)
{
    if (m.empty())
        return "an empty matrix";
    String s = format("%dx%d %s", m.rows, m.cols, depthToString(m.depth()));
    if (m.channels() > 1)
        s += format("C%d", m.channels());
    return s;
}

Mat toPointMatrix(InputArray points, int dims, const char* what)
{
    if (points.empty())
        return Mat(0, dims, CV_64F);
    Mat m = points.getMat();
    if (m.depth() != CV_32F && m.depth() != CV_64F)
        CV_Error(Error::StsBadSize, format("%s must be CV_32F or CV_64F, got %s", what, describeMat(m).c_str()));
    Mat out;
    if (m.channels() == 1 && m.cols == dims && m.dims == 2)
        m.convertTo(out, CV_64F);
    else if (m.channels() == dims && (m.cols == 1 || m.rows == 1))
        m.reshape(1, (int)m.total()).convertTo(out, CV_64F);
    else
        CV_Error(Error::StsBadSize, format("%s must be an Nx%d 1-channel or Nx1/1xN %d-channel array, got %s",
                                           what, dims, dims, describeMat(m).c_str()));
    return out.isContinuous() ? out : out.clone();
}

void checkFinite(const Mat& m, const char* what)
{
    CV_Assert(m.depth() == CV_64F && m.channels() == 1);
    for (int i = 0; i < m.rows; ++i)
    {
        const double* row = m.ptr<double>(i);
        for (int j = 0; j < m.cols; ++j)
            if (!std::isfinite(row[j]))
                CV_Error(Error::StsBadArg, format("%s must be finite, entry (%d,%d) is %g", what, i, j, row[j]));
    }
}

Mat toColumnVector(InputArray v, const char* what)
{
    if (v.empty())
        return Mat(0, 1, CV_64F);
    Mat m = v.getMat();
    if (m.channels() != 1 || m.dims != 2 || (m.rows != 1 && m.cols != 1))
        CV_Error(Error::StsBadSize, format("%s must be a 1-channel row or column vector, got %s", what,
                                           describeMat(m).c_str()));
    Mat out;
    m.reshape(1, (int)m.total()).convertTo(out, CV_64F);
    return out;
}

Mat checkCovariance(InputArray A, int n, const char* what, bool definite)
{
    if (A.empty())
        CV_Error(Error::StsBadArg, format("%s must be a symmetric positive %s %dx%d matrix, got an empty one", what,
                                          definite ? "definite" : "semi-definite", n, n));
    Mat m = A.getMat();
    if (m.channels() != 1 || m.rows != n || m.cols != n)
        CV_Error(Error::StsBadArg, format("%s must be a symmetric positive %s %dx%d matrix, got %s", what,
                                          definite ? "definite" : "semi-definite", n, n, describeMat(m).c_str()));
    Mat c;
    m.convertTo(c, CV_64F);
    const char* kind = definite ? "definite" : "semi-definite";
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            if (!std::isfinite(c.at<double>(i, j)))
                CV_Error(Error::StsBadArg, format("%s must be finite, entry (%d,%d) is %g", what, i, j, c.at<double>(i, j)));
    // Scale-invariant: the entries may mix units (px^2, rad^2, mm^2), so no tolerance is relative to max|A|.
    // The diagonal must be >= 0 (> 0 if definite); symmetry is relative to sqrt(a_ii a_jj); then the
    // correlation matrix D^-1/2 A D^-1/2 of the entries with a positive variance must be positive
    // (semi-)definite, and an entry whose variance is zero must be uncorrelated with every other.
    std::vector<int> active;
    for (int i = 0; i < n; ++i)
    {
        const double d = c.at<double>(i, i);
        if (definite ? !(d > 0) : !(d >= 0))
            CV_Error(Error::StsBadArg, format("%s must be positive %s, its diagonal entry (%d,%d) is %g", what, kind,
                                              i, i, d));
        if (d > 0)
            active.push_back(i);
    }
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
        {
            const double sij = std::sqrt(c.at<double>(i, i)) * std::sqrt(c.at<double>(j, j));
            const double a = c.at<double>(i, j), b = c.at<double>(j, i);
            if (std::abs(a - b) > 1e-9 * sij)
                CV_Error(Error::StsBadArg, format("%s must be symmetric, entries (%d,%d)=%g and (%d,%d)=%g differ", what,
                                                  i, j, a, j, i, b));
            if (sij == 0 && a != 0)
                CV_Error(Error::StsBadArg, format("%s must be positive %s, entry (%d,%d)=%g is nonzero although the "
                                                  "variance of entry %d is zero", what, kind, i, j, a,
                                                  c.at<double>(i, i) == 0 ? i : j));
        }
    Mat sym = 0.5 * (c + c.t());
    const int na = (int)active.size();
    if (na == 0)
        return sym;  // all variances zero (e.g. no calibration error): nothing is random, nothing more to check
    Eigen::MatrixXd corr(na, na);
    for (int a = 0; a < na; ++a)
        for (int b = 0; b < na; ++b)
            corr(a, b) = sym.at<double>(active[a], active[b]) /
                         (std::sqrt(sym.at<double>(active[a], active[a])) * std::sqrt(sym.at<double>(active[b], active[b])));
    // The eigenvalues of a correlation matrix lie in [0, na]; rounding moves them by a few ulps of na.
    const double tol = 1e-12 * std::max(na, 1);
    // The usual, clearly definite matrix first, by a Cholesky factorization (several times cheaper than the
    // eigenvalues): corr - margin I factorizing means a smallest eigenvalue above margin less the factorization's
    // backward error (below na^2 eps |corr|, |corr| <= na), so above tol: the verdict of the eigenvalue test.
    // Otherwise the smallest eigenvalue decides (and goes into the message).
    const double margin = 2 * tol + 4.0 * na * na * na * DBL_EPSILON;
    bool diagonal = true;  // corr = I, all eigenvalues 1
    for (int a = 0; a < na && diagonal; ++a)
        for (int b = 0; b < a && diagonal; ++b)
            diagonal = corr(a, b) == 0;
    if (diagonal)
        return sym;
    if (Eigen::LLT<Eigen::MatrixXd>(corr - margin * Eigen::MatrixXd::Identity(na, na)).info() == Eigen::Success)
        return sym;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(corr, Eigen::EigenvaluesOnly);
    const double minEig = na > 0 ? es.eigenvalues()(0) : 0.0;
    if (definite ? !(minEig > tol) : !(minEig >= -tol))
        CV_Error(Error::StsBadArg, format("%s must be positive %s, the smallest eigenvalue of its correlation matrix "
                                          "is %g", what, kind, minEig));
    return sym;
}

Mat expandImagePointCov(InputArray cov, int numViews, const char* what)
{
    const int n = 2 * numViews;
    if (cov.empty())
        return Mat::eye(n, n, CV_64F);
    const Mat m = cov.getMat();
    if (m.channels() == 1 && m.rows == 1 && m.cols == 1)
    {
        Mat var;
        m.convertTo(var, CV_64F);
        const double v = var.at<double>(0);
        if (!(std::isfinite(v) && v > 0))
            CV_Error(Error::StsBadArg, format("%s given as 1x1 must be a positive finite variance sigma_p^2, got %g", what, v));
        return Mat::eye(n, n, CV_64F) * v;
    }
    if (m.channels() == 1 && m.rows == n && m.cols == 2 && n != 2)
    {
        Mat blocks;
        m.convertTo(blocks, CV_64F);
        Mat full = Mat::zeros(n, n, CV_64F);
        for (int i = 0; i < numViews; ++i)
            blocks.rowRange(2 * i, 2 * i + 2).copyTo(full(Rect(2 * i, 2 * i, 2, 2)));
        return checkCovariance(full, n, what, true);
    }
    if (m.channels() == 1 && m.rows == n && m.cols == n)
        return checkCovariance(m, n, what, true);
    CV_Error(Error::StsBadArg, format("%s must be empty, 1x1 (sigma_p^2), %dx2 (per-view 2x2 blocks) or %dx%d, got %s",
                                      what, n, n, n, describeMat(m).c_str()));
}

Mat squareRoot(const Mat& S)
{
    const int n = S.rows;
    std::vector<int> idx;
    for (int i = 0; i < n; ++i)
        if (S.at<double>(i, i) > 0)
            idx.push_back(i);
    const int m = (int)idx.size();
    Eigen::MatrixXd B(m, m);
    for (int a = 0; a < m; ++a)
        for (int b = 0; b < m; ++b)
            B(a, b) = S.at<double>(idx[a], idx[b]);
    Mat L = Mat::zeros(n, n, CV_64F);
    bool diagonal = true;
    for (int a = 0; a < m && diagonal; ++a)
        for (int b = 0; b < m && diagonal; ++b)
            diagonal = a == b || B(a, b) == 0;
    if (diagonal)
    {
        // The Cholesky factor of a diagonal matrix, as the factorization below computes it: sqrt of each pivot.
        for (int a = 0; a < m; ++a)
            L.at<double>(idx[a], idx[a]) = std::sqrt(B(a, a));
        return L;
    }
    Eigen::MatrixXd Lb;
    Eigen::LLT<Eigen::MatrixXd> llt(B);
    if (llt.info() != Eigen::Success)
    {
        // Exactly singular (perfectly correlated components): the Cholesky factor of B + 1e-12 diag(B), the limit
        // of the Cholesky factors of the nearly singular matrices around it. The UT depends on the square root
        // chosen, so switching to another factorization here would make its result jump at singularity.
        llt.compute(B + 1e-12 * Eigen::MatrixXd(B.diagonal().asDiagonal()));
    }
    if (llt.info() == Eigen::Success)
        Lb = llt.matrixL();
    else
    {
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B);
        Lb = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
    }
    for (int a = 0; a < m; ++a)
        for (int b = 0; b < m; ++b)
            L.at<double>(idx[a], idx[b]) = Lb(a, b);
    return L;
}

Mat stackStereoImagePoints(InputArray imagePoints1, InputArray imagePoints2)
{
    const Mat p1 = toPointMatrix(imagePoints1, 2, "imagePoints1");
    const Mat p2 = toPointMatrix(imagePoints2, 2, "imagePoints2");
    if (p1.rows != p2.rows)
        CV_Error(Error::StsBadSize, format("imagePoints1 and imagePoints2 must have the same number of points, got %d and %d",
                                           p1.rows, p2.rows));
    Mat stacked(p1.rows, 4, CV_64F);
    if (p1.rows > 0)
        hconcat(p1, p2, stacked);
    return stacked;
}

Mat whitener(const Mat& S)
{
    const int n = S.rows;
    Eigen::MatrixXd e(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            e(i, j) = S.at<double>(i, j);
    Eigen::LLT<Eigen::MatrixXd> llt(e);
    CV_Assert(llt.info() == Eigen::Success);
    const Eigen::MatrixXd Linv = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
    Mat W(n, n, CV_64F);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            W.at<double>(i, j) = Linv(i, j);
    return W;
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

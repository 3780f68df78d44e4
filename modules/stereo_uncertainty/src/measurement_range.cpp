// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// ANALYSIS_ELLIPSOID: min and max of a measurement over the confidence ellipsoid of its points, in whitened
// coordinates (a ball). Exact for the segment length (a quadratic over a ball: the secular equation), a
// multi-start projected Newton method for the others.
#include "precomp.hpp"
#include "measurement_range.hpp"

#include <Eigen/SVD>

namespace cv {
namespace stereo_uncertainty {
namespace detail {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/** The root x in (0, hi] of a decreasing function f(x) - target, f(hi) <= target, by bisection: 200 halvings
resolve any root above 1e-60 hi to the last bit. Returns the upper end of the final bracket, where
f <= target (so the point it gives is feasible). */
template <class F>
static double decreasingRoot(F f, double target, double hi)
{
    double lo = 0;
    for (int it = 0; it < 200 && hi - lo > 0; ++it)
    {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi)
            break;
        if (f(mid) > target)
            lo = mid;
        else
            hi = mid;
    }
    return hi;
}

void normRangeOverBall(const Eigen::Vector3d& a, const MatrixXd& D, double rho, double& lo, double& hi, VectorXd* argMin,
                       VectorXd* argMax)
{
    const int k = (int)D.cols();
    if (argMin) *argMin = VectorXd::Zero(k);
    if (argMax) *argMax = VectorXd::Zero(k);
    lo = hi = a.norm();
    if (k == 0 || !(rho > 0))
        return;
    const Eigen::JacobiSVD<MatrixXd> svd(D, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const VectorXd& s = svd.singularValues();  // descending
    int r = 0;
    while (r < s.size() && s(r) > 1e-14 * s(0))
        ++r;
    if (r == 0)
        return;  // D = 0: r does not depend on w
    const MatrixXd U = svd.matrixU().leftCols(r), V = svd.matrixV().leftCols(r);
    const VectorXd ap = U.transpose() * a;
    const double aperp2 = (a - U * ap).squaredNorm();
    // Signs: F(t) = sum (alpha_i + s_i t_i)^2 + aperp2 with alpha_i = |ap_i| >= 0 (t_i -> sign_i t_i).
    VectorXd alpha = ap.cwiseAbs(), sign(r), t(r);
    for (int i = 0; i < r; ++i)
        sign(i) = ap(i) >= 0 ? 1.0 : -1.0;
    double sa2 = 0;  // sum s_i^2 alpha_i^2
    for (int i = 0; i < r; ++i)
        sa2 += s(i) * s(i) * alpha(i) * alpha(i);
    const double rho2 = rho * rho;

    // ---- max: on the sphere, t_i (mu - s_i^2) = s_i alpha_i with mu >= s_1^2 ----
    // With delta = mu - s_1^2 >= 0 and the gaps g_i = s_1^2 - s_i^2 >= 0: t_i = s_i alpha_i / (delta + g_i). The
    // gaps are formed once, as (s_1 - s_i)(s_1 + s_i): g_i = 0 exactly when s_i = s_1, and delta + g_i never
    // cancels. (Written as delta + s_1^2 - s_i^2, a root delta far below the rounding of s_1^2 gave 0/0 = NaN for
    // the top direction in the hard case: the symmetric x-segment, alpha_1 = 0, at z = 32.5 mm on the endoscope.)
    // A term with alpha_i = 0 has t_i = 0 for every delta, also at delta = 0 where the quotient would be 0/0.
    {
        VectorXd gap(r);
        for (int i = 0; i < r; ++i)
            gap(i) = (s(0) - s(i)) * (s(0) + s(i));
        auto tOf = [&](double d, int i) { return alpha(i) > 0 ? s(i) * alpha(i) / (d + gap(i)) : 0.0; };
        // phi(delta) = |t(delta)|^2, decreasing on delta > 0. Without the top directions (gap 0), phi(0) is finite;
        // an alpha_i > 0 with gap_i = 0 makes phi(0+) infinite: a root delta > 0 then always exists.
        auto phi = [&](double d) {
            double sum = 0;
            for (int i = 0; i < r; ++i)
            {
                const double q = tOf(d, i);
                sum += q * q;
            }
            return sum;
        };
        bool topAligned = false;  // a'_i != 0 for some i of the largest singular value
        double phi0 = 0;          // phi(0) over the other directions
        for (int i = 0; i < r; ++i)
        {
            if (gap(i) > 0)
            {
                const double q = tOf(0, i);
                phi0 += q * q;
            }
            else if (alpha(i) > 0)
                topAligned = true;
        }
        // phi(b) <= sum s_i^2 alpha_i^2 / b^2 = rho^2 brackets the root (b = 0 only when sa2 underflows).
        const double bracket = std::sqrt(sa2) / rho;
        if ((topAligned || phi0 > rho2) && bracket > 0)
        {
            const double delta = decreasingRoot(phi, rho2, bracket);
            for (int i = 0; i < r; ++i)
                t(i) = tOf(delta, i);
        }
        else
        {
            // Hard case (alpha_i = 0 on the top singular directions and phi(0) <= rho^2): mu = s_1^2, t_i from
            // delta = 0 off the top directions, the remaining budget below along a top one.
            for (int i = 0; i < r; ++i)
                t(i) = gap(i) > 0 ? tOf(0, i) : 0.0;
            const double n2 = t.squaredNorm();
            if (n2 > rho2)  // only when sa2 underflowed: keep the point feasible
                t *= std::sqrt(rho2 / n2);
        }
        // Hard case or rounding: the remaining budget goes to the top singular direction,
        // t_1 = sqrt(rho^2 - sum_{i>1} t_i^2), which only increases F since alpha_1, t_1 >= 0.
        if (t.squaredNorm() < rho2)
        {
            double others = 0;
            for (int i = 1; i < r; ++i)
                others += t(i) * t(i);
            t(0) = std::sqrt(std::max(0.0, rho2 - others));
        }
        double F = aperp2;
        for (int i = 0; i < r; ++i)
            F += (alpha(i) + s(i) * t(i)) * (alpha(i) + s(i) * t(i));
        hi = std::sqrt(F);
        if (argMax)
            *argMax = V * sign.cwiseProduct(t);
    }

    // ---- min ----
    {
        double inside = 0;  // |t*|^2 of the zero of the quadratic, t*_i = -alpha_i / s_i
        for (int i = 0; i < r; ++i)
            inside += (alpha(i) / s(i)) * (alpha(i) / s(i));
        double F = aperp2;
        if (inside <= rho2)
        {
            for (int i = 0; i < r; ++i)
                t(i) = -alpha(i) / s(i);
        }
        else
        {
            auto psi = [&](double nu) {
                double sum = 0;
                for (int i = 0; i < r; ++i)
                {
                    const double q = s(i) * alpha(i) / (s(i) * s(i) + nu);
                    sum += q * q;
                }
                return sum;
            };
            const double nu = decreasingRoot(psi, rho2, std::sqrt(sa2) / rho);
            for (int i = 0; i < r; ++i)
            {
                t(i) = -s(i) * alpha(i) / (s(i) * s(i) + nu);
                const double res = alpha(i) * nu / (s(i) * s(i) + nu);  // alpha_i + s_i t_i without cancellation
                F += res * res;
            }
        }
        lo = std::sqrt(F);
        if (argMin)
            *argMin = V * sign.cwiseProduct(t);
    }
}

namespace {

//! r(center + S w) and its gradient S^T dr/dy in the whitened coordinates, times `sign` (+1 max, -1 min).
class BallObjective
{
public:
    BallObjective(const Measurement& m, int M, const VectorXd& c, const MatrixXd& S, double sign)
        : m_(m), M_(M), c_(c), S_(S), sign_(sign), y_(3 * M), gy_(3 * M)
    {}
    int dims() const { return (int)S_.cols(); }
    bool value(const VectorXd& w, double& h) const
    {
        Eigen::Map<VectorXd>(y_.data(), 3 * M_) = c_ + S_ * w;
        double r;
        if (m_.value(y_.data(), M_, r) != MEASUREMENT_OK || !std::isfinite(r))
            return false;
        h = sign_ * r;
        return true;
    }
    bool gradient(const VectorXd& w, double& h, VectorXd& g) const
    {
        if (!value(w, h) || m_.gradient(y_.data(), M_, gy_.data()) != MEASUREMENT_OK)
            return false;
        g = sign_ * (S_.transpose() * Eigen::Map<const VectorXd>(gy_.data(), 3 * M_));
        return g.allFinite();
    }
    //! Central differences of the gradient, symmetrized. Step 1e-5 (w is in units of standard deviations):
    //! truncation O(1e-10) relative, far below what Newton's convergence needs.
    bool hessian(const VectorXd& w, MatrixXd& H) const
    {
        const int k = dims();
        const double eta = 1e-5;
        H.resize(k, k);
        VectorXd wp = w, gp, gm;
        double h;
        for (int j = 0; j < k; ++j)
        {
            wp(j) = w(j) + eta;
            if (!gradient(wp, h, gp))
                return false;
            wp(j) = w(j) - eta;
            if (!gradient(wp, h, gm))
                return false;
            wp(j) = w(j);
            H.col(j) = (gp - gm) / (2 * eta);
        }
        H = 0.5 * (H + H.transpose()).eval();
        return H.allFinite();
    }

private:
    const Measurement& m_;
    int M_;
    const VectorXd& c_;
    const MatrixXd& S_;
    double sign_;
    mutable std::vector<double> y_, gy_;
};

//! The largest h over the ball |w| <= rho found from several starts.
class BallMaximizer
{
public:
    BallMaximizer(const BallObjective& f, double rho) : f_(f), rho_(rho), best_(-std::numeric_limits<double>::infinity()) {}

    double run()
    {
        const int k = f_.dims();
        const VectorXd zero = VectorXd::Zero(k);
        double h0;
        VectorXd g0;
        if (!f_.gradient(zero, h0, g0))
            return best_;
        record(h0);
        std::vector<VectorXd> starts;
        if (g0.norm() > 0)
            starts.push_back(rho_ * g0.normalized());
        // The principal curvature directions: r can grow faster along them than along the gradient (e.g. the
        // length of a short segment whose end points are uncertain mostly across it).
        MatrixXd H0;
        if (f_.hessian(zero, H0))
        {
            const Eigen::SelfAdjointEigenSolver<MatrixXd> es(H0);  // ascending eigenvalues
            for (int i = 0; i < std::min(3, k); ++i)
            {
                const VectorXd v = es.eigenvectors().col(k - 1 - i);
                starts.push_back(rho_ * v);
                starts.push_back(-rho_ * v);
            }
        }
        for (const VectorXd& w0 : starts)
        {
            VectorXd w = w0;
            double mu = 0;
            sphereSearch(w, mu);
            if (mu < 0)
                interiorSearch(w);  // the gradient points inwards: the maximum is inside
        }
        return best_;
    }

private:
    void record(double h) { best_ = std::max(best_, h); }

    VectorXd toSphere(const VectorXd& w) const
    {
        const double n = w.norm();
        return n > 0 ? VectorXd(rho_ / n * w) : w;
    }

    //! Newton iterations on the KKT system grad h = mu w, |w| = rho, with backtracking and a gradient fallback.
    void sphereSearch(VectorXd& w, double& mu)
    {
        const int k = f_.dims();
        w = toSphere(w);
        double h;
        VectorXd g;
        if (!f_.gradient(w, h, g))
            return;
        record(h);
        for (int it = 0; it < 100; ++it)
        {
            mu = g.dot(w) / (rho_ * rho_);
            const VectorXd gt = g - mu * w;  // tangent gradient
            if (gt.norm() <= 1e-14 * (g.norm() + 1e-300))
                break;
            bool moved = false;
            MatrixXd H;
            if (f_.hessian(w, H))
            {
                MatrixXd K(k + 1, k + 1);
                K.topLeftCorner(k, k) = H - mu * MatrixXd::Identity(k, k);
                K.topRightCorner(k, 1) = w;
                K.bottomLeftCorner(1, k) = w.transpose();
                K(k, k) = 0;
                VectorXd rhs = VectorXd::Zero(k + 1);
                rhs.head(k) = -gt;
                const VectorXd s = K.fullPivLu().solve(rhs).head(k);
                if (s.allFinite() && gt.dot(s) > 0)
                    moved = lineSearch(w, h, g, s, 1.0, 30);
            }
            if (!moved)
                moved = lineSearch(w, h, g, gt, rho_ / gt.norm(), 60);
            if (!moved)
                break;
        }
        mu = g.dot(w) / (rho_ * rho_);
    }

    //! w <- rho normalize(w + tau d) for the first tau = tau0, tau0/2, ... that increases h.
    bool lineSearch(VectorXd& w, double& h, VectorXd& g, const VectorXd& d, double tau0, int tries)
    {
        double tau = tau0;
        for (int i = 0; i < tries; ++i, tau *= 0.5)
        {
            if (acceptIfBetter(toSphere(w + tau * d), w, h, g))
                return true;
        }
        return false;
    }

    //! Moves (w, h, g) to wn when h increases there (and records it); false otherwise.
    bool acceptIfBetter(const VectorXd& wn, VectorXd& w, double& h, VectorXd& g)
    {
        double hn;
        VectorXd gn;
        if (!f_.gradient(wn, hn, gn) || !(hn > h))
            return false;
        w = wn;
        h = hn;
        g = gn;
        record(h);
        return true;
    }

    //! Projected gradient ascent inside the ball (for maxima at a non-smooth interior point, e.g. an angle of pi).
    void interiorSearch(VectorXd w)
    {
        double h;
        VectorXd g;
        if (!f_.gradient(w, h, g))
            return;
        double tau = 0.1 * rho_ / std::max(g.norm(), 1e-300);
        for (int it = 0; it < 500; ++it)
        {
            bool moved = false;
            for (int i = 0; i < 60 && !moved; ++i, tau *= 0.5)
            {
                VectorXd wn = w + tau * g;
                if (wn.norm() > rho_)
                    wn = toSphere(wn);
                moved = acceptIfBetter(wn, w, h, g);
            }
            if (!moved)
                break;
            tau *= 4;  // undo the last halving and try a longer step next time
        }
    }

    const BallObjective& f_;
    double rho_;
    double best_;
};

}  // namespace

int measurementRangeOverBall(const Measurement& m, int M, const VectorXd& c, const MatrixXd& S, double rho, double& lo,
                             double& hi)
{
    double r0;
    std::vector<double> g0(3 * M);
    if (m.value(c.data(), M, r0) != MEASUREMENT_OK || m.gradient(c.data(), M, g0.data()) != MEASUREMENT_OK)
        return MEASUREMENT_DEGENERATE;
    if (!std::isfinite(r0) || !c.allFinite() || !S.allFinite())
        return MEASUREMENT_NOT_FINITE;
    lo = hi = r0;
    if (S.cols() == 0 || !(rho > 0))
        return MEASUREMENT_OK;
    if (M == 2 && dynamic_cast<const ExactSegmentRange*>(&m))
    {
        const Eigen::Vector3d a = c.segment<3>(3) - c.segment<3>(0);
        const MatrixXd D = S.middleRows(3, 3) - S.topRows(3);
        normRangeOverBall(a, D, rho, lo, hi);
    }
    else
    {
        // The maximizer records only finite values (BallObjective rejects the others) and starts at r0.
        const BallObjective fmax(m, M, c, S, 1.0), fmin(m, M, c, S, -1.0);
        hi = std::max(r0, BallMaximizer(fmax, rho).run());
        lo = std::min(r0, -BallMaximizer(fmin, rho).run());
    }
    return std::isfinite(lo) && std::isfinite(hi) ? MEASUREMENT_OK : MEASUREMENT_NOT_FINITE;
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

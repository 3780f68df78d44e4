// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "precomp.hpp"
#include "triangulation_problem.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

bool isDiagonalWhitener(const Mat& whiten)
{
    for (int a = 1; a < whiten.rows; ++a)
        for (int b = 0; b < a; ++b)
            if (whiten.at<double>(a, b) != 0)
                return false;
    return true;
}

bool TriangulationProblem::residual(const Vec3d& x, Mat& r, Mat* Rx) const
{
    const int n2 = 2 * numViews_;
    r.create(n2, 1, CV_64F);
    if (Rx)
        Rx->create(n2, 3, CV_64F);
    return residual(x, r.ptr<double>(), Rx ? Rx->ptr<double>() : 0);
}

bool TriangulationProblem::residual(const Vec3d& x, double* r, double* Rx) const
{
    const int n = numViews_, n2 = 2 * n;
    // Unwhitened residual e and de/dx, then r = W e with W lower triangular.
    AutoBuffer<double, 64> buf(n2 * 4);
    double* e = buf.data();
    double* Je = e + n2;
    for (int i = 0; i < n; ++i)
    {
        Vec2d y;
        Matx23d dy;
        if (cost_ == COST_REPROJECTION)
        {
            Vec2d proj;
            if (model_->projectPoint(i, x, proj, Rx ? &dy : 0) != STATUS_OK)
                return false;
            y = proj - Vec2d(p_[2 * i], p_[2 * i + 1]);
        }
        else
        {
            const ViewRay& ray = rays_[i];
            const Vec3d d = ray.c - x;
            const double s = ray.v.dot(d);
            const Matx22d M = ray.P - s * ray.Q;
            const double det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
            if (!(std::abs(det) > 0))
                return false;
            const Matx22d Minv(M(1, 1) / det, -M(0, 1) / det, -M(1, 0) / det, M(0, 0) / det);
            y = Minv * (ray.Et * d);
            if (Rx)
                dy = -1.0 * (Minv * (ray.Et + (ray.Q * y) * ray.v.t()));
        }
        e[2 * i] = y[0];
        e[2 * i + 1] = y[1];
        if (Rx)
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 3; ++b)
                    Je[3 * (2 * i + a) + b] = dy(a, b);
    }
    whiten(e, Rx ? Je : 0, r, Rx);
    return true;
}

void TriangulationProblem::whiten(const double* e, const double* Je, double* r, double* Rx) const
{
    const int n2 = 2 * numViews_;
    if (diagonalWhitener_)
    {
        const double* w = whiten_->ptr<double>();
        for (int a = 0; a < n2; ++a)
        {
            const double wa = w[a * (n2 + 1)];
            r[a] = wa * e[a];
            if (Rx)
                for (int b = 0; b < 3; ++b)
                    Rx[3 * a + b] = wa * Je[3 * a + b];
        }
        return;
    }
    for (int a = 0; a < n2; ++a)
    {
        const double* w = whiten_->ptr<double>(a);
        double acc = 0, j0 = 0, j1 = 0, j2 = 0;
        for (int b = 0; b <= a; ++b)
        {
            acc += w[b] * e[b];
            if (Rx)
            {
                j0 += w[b] * Je[3 * b];
                j1 += w[b] * Je[3 * b + 1];
                j2 += w[b] * Je[3 * b + 2];
            }
        }
        r[a] = acc;
        if (Rx)
        {
            Rx[3 * a] = j0;
            Rx[3 * a + 1] = j1;
            Rx[3 * a + 2] = j2;
        }
    }
}

int TriangulationProblem::hessian(const Vec3d& x, const ProjectionHessian* second, double* r, double* Rx,
                                  Matx33d& H) const
{
    const int n = numViews_, n2 = 2 * n;
    if (cost_ == COST_REPROJECTION && !second)
        return -1;
    CV_DbgAssert(cost_ != COST_REPROJECTION || dynamic_cast<const ProjectionHessian*>(model_) == second);
    if (diagonalReprojection())
    {
        // Each view's residual, its Jacobian and the Hessian of its projection weighted by w = W^T r = diag(W) .* r
        // in one call: the values of the general path below.
        const double* W = whiten_->ptr<double>();
        Matx33d S = Matx33d::zeros();
        for (int i = 0; i < n; ++i)
        {
            const Vec2d c(W[2 * i * (n2 + 1)], W[(2 * i + 1) * (n2 + 1)]);
            Vec2d ri;
            Matx23d Ri;
            Matx33d Hi;
            if (second->projectPointWithHessian(i, x, Vec2d(p_[2 * i], p_[2 * i + 1]), c, ri, Ri, Hi) != STATUS_OK)
                return 0;
            r[2 * i] = ri[0];
            r[2 * i + 1] = ri[1];
            std::copy(Ri.val, Ri.val + 6, Rx + 6 * i);
            S += Hi;
        }
        gaussNewtonPlusSecondOrder(Rx, S, H);
        return 1;
    }
    if (!residual(x, r, Rx))
        return 0;
    // w = W^T r (W lower triangular): the weights of the unwhitened residual's second derivatives.
    AutoBuffer<double, 8> wbuf(n2);
    double* w = wbuf.data();
    for (int b = 0; b < n2; ++b)
    {
        double acc = whiten_->at<double>(b, b) * r[b];
        if (!diagonalWhitener_)
            for (int a = b + 1; a < n2; ++a)
                acc += whiten_->at<double>(a, b) * r[a];
        w[b] = acc;
    }
    Matx33d S = Matx33d::zeros();
    for (int i = 0; i < n; ++i)
    {
        const Vec2d wi(w[2 * i], w[2 * i + 1]);
        if (cost_ == COST_REPROJECTION)
        {
            Matx33d Hi;
            if (second->projectPointHessian(i, x, wi, Hi) != STATUS_OK)
                return 0;
            S += Hi;
            continue;
        }
        // -(u v^T + v u^T), u = D^T G^T w_i, with D = dy_i/dx = -M^-1 (E^T + Q y v^T) as residual() has it.
        const ViewRay& ray = rays_[i];
        const Vec3d d = ray.c - x;
        const Matx22d M = ray.P - ray.v.dot(d) * ray.Q;
        const double det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
        const Matx22d Minv(M(1, 1) / det, -M(0, 1) / det, -M(1, 0) / det, M(0, 0) / det);
        const Vec2d y = Minv * (ray.Et * d);
        const Matx23d D = -1.0 * (Minv * (ray.Et + (ray.Q * y) * ray.v.t()));
        const Vec3d u = D.t() * ((Minv * ray.Q).t() * wi);
        S -= u * ray.v.t() + ray.v * u.t();
    }
    gaussNewtonPlusSecondOrder(Rx, S, H);
    return 1;
}

void TriangulationProblem::gaussNewtonPlusSecondOrder(const double* Rx, const Matx33d& S, Matx33d& H) const
{
    const int n2 = 2 * numViews_;
    for (int j = 0; j < 3; ++j)
        for (int k = j; k < 3; ++k)
        {
            double acc = 0;
            for (int a = 0; a < n2; ++a)
                acc += Rx[3 * a + j] * Rx[3 * a + k];
            H(j, k) = H(k, j) = acc + 0.5 * (S(j, k) + S(k, j));
        }
}

bool TriangulationProblem::inputJacobians(const Vec3d& x, Mat& Rp, Mat* Rk) const
{
    const int n = numViews_, np = model_->numParams();
    Mat Ek;
    if (Rk)
        Ek = Mat::zeros(2 * n, np, CV_64F);
    if (cost_ == COST_REPROJECTION)
    {
        Rp = -*whiten_;
        if (Rk)
        {
            std::vector<double> jk(2 * np);
            for (int i = 0; i < n; ++i)
            {
                Vec2d proj;
                if (model_->projectPoint(i, x, proj, 0, jk.data()) != STATUS_OK)
                    return false;
                for (int a = 0; a < 2; ++a)
                    for (int j = 0; j < np; ++j)
                        Ek.at<double>(2 * i + a, j) = jk[a * np + j];
            }
        }
    }
    else
    {
        Rp = whiten_->clone();
        if (Rk)
            for (int i = 0; i < n; ++i)
            {
                const ViewRay& ray = rays_[i];
                CV_Assert((int)ray.dParams.size() == 6 * np);
                const double s = ray.v.dot(ray.c - x);
                const Matx22d M = ray.P - s * ray.Q;
                if (!(std::abs(M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0)) > 0))
                    return false;
                const Matx22d Minv = M.inv();
                for (int j = 0; j < np; ++j)
                {
                    const Vec3d dc(ray.dParams[0 * np + j], ray.dParams[1 * np + j], ray.dParams[2 * np + j]);
                    const Vec3d dv(ray.dParams[3 * np + j], ray.dParams[4 * np + j], ray.dParams[5 * np + j]);
                    const Vec2d dy = Minv * (ray.Et * (dc - s * dv));
                    Ek.at<double>(2 * i, j) = dy[0];
                    Ek.at<double>(2 * i + 1, j) = dy[1];
                }
            }
    }
    if (Rk)
        *Rk = *whiten_ * Ek;
    return true;
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

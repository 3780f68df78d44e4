// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The prism endoscope's ray tracing (see PrismModel in models.hpp and doc/prism_model.markdown): closed-form
// back-projection through the lens and the view's two refracting planes with analytic Jacobians by
// forward-mode chain rule, the ray-aiming start of each view, and the forward map by ray aiming (Gauss-Newton
// on the pixel) with its Jacobians from the implicit function theorem. The geometry and its parameters are
// in prism_model.cpp.
#include "precomp.hpp"
#include "prism_model_impl.hpp"
#include "ray_geometry.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {
namespace prism {

// ---- the trace ----------------------------------------------------------------------------------------

template <int N>
bool PrismModelImpl::trace(int view, double u, double v, bool world, V3& c, V3& dir, Eigen::Matrix<double, 3, N>* Dc,
                           Eigen::Matrix<double, 3, N>* Dv, TraceFailure* failure) const
{
    typedef Eigen::Matrix<double, 3, N> D3;
    typedef Eigen::Matrix<double, 2, N> D2;
    constexpr bool withParams = N == L_ALL;
    const Channel& ch = ch_[view];
    const double eta[2] = { 1.0 / g_.glassIndex, g_.glassIndex };

    // 1. affine inverse
    const double yd = (v - g_.cy) / g_.fy;
    const double xd = (u - g_.cx - g_.skew * yd) / g_.fx;
    // 2. inverse radial distortion
    const double r2 = xd * xd + yd * yd;
    const double f = 1 + r2 * (g_.k1 + r2 * g_.k2);
    // 3. ray from the projection centre
    V3 o(0, 0, 0), d = V3(xd * f, yd * f, 1);
    const double wn = d.norm();
    d /= wn;

    D3 Do, Dd;
    if constexpr (N > 0)
    {
        D2 Dxy = D2::Zero();  // d(xd, yd)
        Dxy(0, L_U) = 1 / g_.fx;
        Dxy(0, L_V) = -g_.skew / (g_.fx * g_.fy);
        Dxy(1, L_V) = 1 / g_.fy;
        if constexpr (withParams)
        {
            Dxy(1, L_FY) = -yd / g_.fy;
            Dxy(1, L_CY) = -1 / g_.fy;
            Dxy(0, L_FX) = -xd / g_.fx;
            Dxy(0, L_CX) = -1 / g_.fx;
            Dxy(0, L_SKEW) = -yd / g_.fx;
            Dxy(0, L_FY) = g_.skew * yd / (g_.fx * g_.fy);
            Dxy(0, L_CY) = g_.skew / (g_.fx * g_.fy);
        }
        // d(xu, yu) = (f I + g (xd, yd)(xd, yd)^T) d(xd, yd) + (xd, yd) (r^2 dk1 + r^4 dk2)
        const double gg = 2 * (g_.k1 + 2 * g_.k2 * r2);
        Eigen::Matrix2d J;
        J << f + gg * xd * xd, gg * xd * yd, gg * xd * yd, f + gg * yd * yd;
        D3 Dw = D3::Zero();
        Dw.template topRows<2>() = J * Dxy;
        if constexpr (withParams)
        {
            Dw(0, L_K1) += xd * r2;
            Dw(1, L_K1) += yd * r2;
            Dw(0, L_K2) += xd * r2 * r2;
            Dw(1, L_K2) += yd * r2 * r2;
        }
        Dd = (M3::Identity() - d * d.transpose()) / wn * Dw;
        Do.setZero();
    }

    // 4.-5. the two planes
    for (int j = 0; j < 2; ++j)
    {
        const Plane& pl = ch.plane[j];
        const double nd = pl.n.dot(d);
        if (!(std::abs(nd) > kParallelTol))
        {
            if (failure) *failure = { STATUS_MISSED_SURFACE, j + 1 };
            return false;
        }
        const double s = (pl.d - pl.n.dot(o)) / nd;
        if (!(s > 0))
        {
            if (failure) *failure = { STATUS_MISSED_SURFACE, j + 1 };
            return false;
        }
        const V3 p = o + s * d;
        // vector Snell law, normal oriented against the ray
        const double sigma = nd < 0 ? 1.0 : -1.0;
        const V3 nn = sigma * pl.n;
        const double cosi = -nn.dot(d);  // > 0
        const double e = eta[j];
        const double k = 1 - e * e * (1 - cosi * cosi);
        if (!(k > 0))
        {
            if (failure) *failure = { STATUS_TOTAL_INTERNAL_REFLECTION, j + 1 };
            return false;
        }
        const double sk = std::sqrt(k);
        const double a = e * cosi - sk;
        const V3 t = e * d + a * nn;

        if constexpr (N > 0)
        {
            // intersection: dp = Q (do + s dd) + (-d p^T / nd) dn + d / nd dD, Q = I - d n^T / nd
            const M3 Q = M3::Identity() - d * pl.n.transpose() / nd;
            const D3 Dp = Q * (Do + s * Dd);
            // refraction: dt = (e I - a_c nn nn^T) dd + sigma (a I - a_c nn d^T) dn + (d + a_e nn) de
            const double ac = e - e * e * cosi / sk;
            const M3 Ti = e * M3::Identity() - ac * nn * nn.transpose();
            Dd = Ti * Dd;
            if constexpr (withParams)
            {
                D3 DpP = Dp;
                const M3 Pn = -d * p.transpose() / nd;
                const int ca = j == 0 ? L_A1 : L_A2;
                DpP.col(ca) += Pn * pl.dn.col(0);
                DpP.col(ca + 1) += Pn * pl.dn.col(1);
                DpP.col(ca + 2) += d / nd;
                const M3 Tn = sigma * (a * M3::Identity() - ac * nn * d.transpose());
                Dd.col(ca) += Tn * pl.dn.col(0);
                Dd.col(ca + 1) += Tn * pl.dn.col(1);
                const double ae = cosi + e * (1 - cosi * cosi) / sk;
                const double deta = j == 0 ? -1 / (g_.glassIndex * g_.glassIndex) : 1.0;
                Dd.col(L_NG) += (d + ae * nn) * deta;
                Do = DpP;
            }
            else
                Do = Dp;
        }
        o = p;
        d = t;
    }

    // 6. lens frame -> world frame
    if (world && !identityE_)
    {
        c = R_.transpose() * (o - t_);
        dir = R_.transpose() * d;
        if constexpr (N > 0)
        {
            *Dc = R_.transpose() * Do;
            *Dv = R_.transpose() * Dd;
            if constexpr (withParams)
            {
                for (int j = 0; j < 3; ++j)
                {
                    Dc->col(L_RX + j) += dR_[j].transpose() * (o - t_);
                    Dv->col(L_RX + j) += dR_[j].transpose() * d;
                }
                Dc->template rightCols<3>() -= R_.transpose();
            }
        }
    }
    else
    {
        c = o;
        dir = d;
        if constexpr (N > 0)
        {
            *Dc = Do;
            *Dv = Dd;
            if constexpr (withParams)
                if (world)  // identity E: dR_j are the generators, dc/dt = -I
                {
                    for (int j = 0; j < 3; ++j)
                    {
                        Dc->col(L_RX + j) += dR_[j].transpose() * o;
                        Dv->col(L_RX + j) += dR_[j].transpose() * d;
                    }
                    Dc->template rightCols<3>() -= M3::Identity();
                }
        }
    }
    return true;
}

int PrismModelImpl::backprojectPoint(int view, const Vec2d& imagePoint, Ray& ray, Matx<double, 6, 2>* dImage,
                                     double* dParams) const
{
    checkView(view);
    const double u = imagePoint[0], v = imagePoint[1];
    if (!std::isfinite(u) || !std::isfinite(v))
        return STATUS_INVALID_INPUT;
    if (!inChannel(view, u))
        return STATUS_WRONG_CHANNEL;
    V3 c, d;
    TraceFailure f;
    bool ok;
    Eigen::Matrix<double, 3, L_ALL> Dc, Dv;
    Eigen::Matrix<double, 3, L_PIXEL> Dc2, Dv2;
    if (dParams)
        ok = trace<L_ALL>(view, u, v, true, c, d, &Dc, &Dv, &f);
    else if (dImage)
        ok = trace<L_PIXEL>(view, u, v, true, c, d, &Dc2, &Dv2, &f);
    else
        ok = trace<0>(view, u, v, true, c, d, 0, 0, &f);
    if (!ok)
        return f.status;
    ray.c = Vec3d(c.x(), c.y(), c.z());
    ray.v = Vec3d(d.x(), d.y(), d.z());
    if (dImage)
        for (int r = 0; r < 3; ++r)
            for (int col = 0; col < 2; ++col)
            {
                (*dImage)(r, col) = dParams ? Dc(r, col) : Dc2(r, col);
                (*dImage)(r + 3, col) = dParams ? Dv(r, col) : Dv2(r, col);
            }
    if (dParams)
    {
        std::fill(dParams, dParams + 6 * NUM_PARAMS, 0.0);
        for (int col = L_FX; col < L_ALL; ++col)
        {
            const int k = paramIndexOf(col, view);
            for (int r = 0; r < 3; ++r)
            {
                dParams[r * NUM_PARAMS + k] = Dc(r, col);
                dParams[(r + 3) * NUM_PARAMS + k] = Dv(r, col);
            }
        }
    }
    return STATUS_OK;
}

// The basis of ray_geometry.hpp (the triangulation's) of the plane perpendicular to the unit vector v, as the
// columns of a 3x2 matrix. Ray aiming and its Jacobians do not depend on the choice of basis: a rotation Q of
// the basis turns the residual into Q^T r and the Jacobian into Q^T J, and the Gauss-Newton step
// -J^-1 r and the implicit-function Jacobian J^-1 B^T are the same.
static inline Eigen::Matrix<double, 3, 2> perpendicularBasis(const V3& v)
{
    const Matx23d E = detail::perpendicularBasis(Vec3d(v.x(), v.y(), v.z()));
    Eigen::Matrix<double, 3, 2> B;
    B << E(0, 0), E(1, 0),
         E(0, 1), E(1, 1),
         E(0, 2), E(1, 2);
    return B;
}

// Ray aiming from the pixel p (the start): Gauss-Newton with step halving on b(p) = 0. On STATUS_OK, p is
// the pixel whose lens-frame ray (c, v) passes through x to 1e-9 mm.
int PrismModelImpl::aim(int view, const V3& x, V2& p, V3& c, V3& v) const
{
    typedef Eigen::Matrix<double, 3, L_PIXEL> D;
    D Dc, Dv;
    TraceFailure f;
    if (!trace<L_PIXEL>(view, p.x(), p.y(), false, c, v, &Dc, &Dv, &f))
        return f.status;

    const int maxIterations = 50, maxHalvings = 40;
    const double stepTol = 1e-10;      // px: stop when the Newton step is below this
    const double residualTol = 1e-9;   // mm: accept the converged pixel only if |b| is below this
    bool converged = false;
    int failStatus = STATUS_NO_CONVERGENCE;
    Eigen::Matrix<double, 3, 2> B = perpendicularBasis(v);
    V2 r = B.transpose() * (c - x);
    double rn = r.norm();
    for (int it = 0; it < maxIterations && !converged; ++it)
    {
        const double s = v.dot(x - c);
        const Eigen::Matrix2d J = B.transpose() * (Dc + s * Dv);
        const double det = J.determinant();
        if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
            break;
        const V2 step = -J.inverse() * r;
        if (!step.allFinite())
            break;
        if (step.norm() < stepTol)
        {
            converged = rn < residualTol;
            p += step;
            break;
        }
        double lambda = 1;
        bool accepted = false;
        int lastFailure = STATUS_NO_CONVERGENCE;
        for (int h = 0; h < maxHalvings; ++h, lambda *= 0.5)
        {
            const V2 pt = p + lambda * step;
            V3 ct, vt;
            D Dct, Dvt;
            if (!trace<L_PIXEL>(view, pt.x(), pt.y(), false, ct, vt, &Dct, &Dvt, &f))
            {
                lastFailure = f.status;
                continue;
            }
            const Eigen::Matrix<double, 3, 2> Bt = perpendicularBasis(vt);
            const V2 rt = Bt.transpose() * (ct - x);
            const double rtn = rt.norm();
            if (rtn < rn || lambda * step.norm() < stepTol)
            {
                p = pt; c = ct; v = vt; Dc = Dct; Dv = Dvt; B = Bt; r = rt; rn = rtn;
                accepted = true;
                if (lambda * step.norm() < stepTol)
                    converged = rn < residualTol;
                break;
            }
            lastFailure = STATUS_NO_CONVERGENCE;
        }
        if (!accepted)
        {
            failStatus = lastFailure;
            break;
        }
        // Creeping along the edge of the totally reflected region (or of the region whose rays miss a
        // plane): the point could be seen only through it.
        if (lambda < 1e-6 && (lastFailure == STATUS_TOTAL_INTERNAL_REFLECTION || lastFailure == STATUS_MISSED_SURFACE))
        {
            failStatus = lastFailure;
            break;
        }
        if (rn == 0)
            converged = true;
    }
    if (!converged)
        return failStatus;
    return STATUS_OK;
}

int PrismModelImpl::projectPoint(int view, const Vec3d& worldPoint, Vec2d& imagePoint, Matx23d* dPoint,
                                 double* dParams) const
{
    checkView(view);
    const V3 X(worldPoint[0], worldPoint[1], worldPoint[2]);
    if (!X.allFinite())
        return STATUS_INVALID_INPUT;
    const V3 x = identityE_ ? X : V3(R_ * X + t_);  // lens frame
    const Channel& ch = ch_[view];

    // Every ray of the view leaves plane 2 into the half-space on its scene side: a point elsewhere
    // (behind the lens, between the lens and the prism, inside the prism) is behind the view.
    const Plane& exitPlane = ch.plane[1];
    if (!(ch.sceneSide * (exitPlane.n.dot(x) - exitPlane.d) > 0))
        return STATUS_BEHIND_VIEW;
    // Start: the virtual pinhole of the view.
    const V3 rel = x - ch.centre;
    if (!(rel.z() > 1e-9 * rel.norm()))
        return STATUS_BEHIND_VIEW;
    const double ta = std::min(std::max(rel.x() / rel.z(), ch.tanMin[0]), ch.tanMax[0]);
    const double tb = std::min(std::max(rel.y() / rel.z(), ch.tanMin[1]), ch.tanMax[1]);
    V2 p = ch.poly.transpose() * cubicTerms(ta, tb);

    V3 c, v;
    const V2 start = p;
    int status = aim(view, x, p, c, v);
    if (status != STATUS_OK && (start - ch.centrePixel).norm() > 1)
    {
        // A start without a ray (e.g. in the totally reflected corners) or a poor one (a point near the edge
        // of the field): try again from the view's centre pixel, and report that attempt's outcome.
        p = ch.centrePixel;
        status = aim(view, x, p, c, v);
    }
    if (status != STATUS_OK)
        return status;
    if (!(v.dot(x - c) > 0))
        return STATUS_BEHIND_VIEW;
    if (!inChannel(view, p.x()))
    {
        // A pixel on the split itself comes back within the iteration's precision of it, on either side:
        // within splitTol it belongs to the view (and is moved onto the view's side).
        const double splitTol = 1e-9;  // px, the ray-aiming precision with a margin
        if (std::abs(p.x() - g_.uSplit) > splitTol)
            return STATUS_WRONG_CHANNEL;
        p.x() = view == 0 ? std::nextafter(g_.uSplit, -HUGE_VAL) : g_.uSplit;
    }
    imagePoint = Vec2d(p.x(), p.y());

    if (dPoint || dParams)
    {
        // Implicit function theorem on B^T (I - v v^T)(c - X) = 0 in the world frame.
        V3 cw, vw;
        Eigen::Matrix<double, 3, L_ALL> Dcw, Dvw;
        Eigen::Matrix<double, 3, L_PIXEL> Dcp, Dvp;
        bool ok;
        if (dParams)
            ok = trace<L_ALL>(view, p.x(), p.y(), true, cw, vw, &Dcw, &Dvw, 0);
        else
            ok = trace<L_PIXEL>(view, p.x(), p.y(), true, cw, vw, &Dcp, &Dvp, 0);
        if (!ok)
            return STATUS_NO_CONVERGENCE;  // cannot happen: the same pixel traced above
        const double s = vw.dot(X - cw);
        const Eigen::Matrix<double, 3, 2> Bw = perpendicularBasis(vw);
        Eigen::Matrix2d J;
        if (dParams)
            J = Bw.transpose() * (Dcw.leftCols<2>() + s * Dvw.leftCols<2>());
        else
            J = Bw.transpose() * (Dcp + s * Dvp);
        const Eigen::Matrix2d Ji = J.inverse();
        if (dPoint)
        {
            const Eigen::Matrix<double, 2, 3> G = Ji * Bw.transpose();
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 3; ++b)
                    (*dPoint)(a, b) = G(a, b);
        }
        if (dParams)
        {
            const Eigen::Matrix<double, 2, L_ALL> G =
                -Ji * Bw.transpose() * (Dcw + s * Dvw);
            std::fill(dParams, dParams + 2 * NUM_PARAMS, 0.0);
            for (int col = L_FX; col < L_ALL; ++col)
            {
                const int k = paramIndexOf(col, view);
                dParams[k] = G(0, col);
                dParams[NUM_PARAMS + k] = G(1, col);
            }
        }
    }
    return STATUS_OK;
}

// The ray-aiming start of a view: trace a grid of its pixels, take the least-squares centre of the rays
// and fit pixel = cubic(direction tangents) by linear least squares.
void PrismModelImpl::buildStart(int view)
{
    Channel& ch = ch_[view];
    const int G = 41;
    const double w = g_.imageSize.width, h = g_.imageSize.height;
    const double u0 = view == 0 ? -0.5 : g_.uSplit, u1 = view == 0 ? g_.uSplit : w - 0.5;
    std::vector<V3> cs, vs;
    std::vector<V2> ps;
    cs.reserve(G * G); vs.reserve(G * G); ps.reserve(G * G);
    for (int i = 0; i < G; ++i)
        for (int j = 0; j < G; ++j)
        {
            // Grid strictly inside the half (the split column itself belongs to view 1).
            const double u = u0 + (u1 - u0) * (i + 0.5) / G, v = -0.5 + h * (j + 0.5) / G;
            V3 c, d;
            if (trace<0>(view, u, v, false, c, d, 0, 0, 0) && d.z() > 1e-3)
            {
                cs.push_back(c);
                vs.push_back(d);
                ps.push_back(V2(u, v));
            }
        }
    const int n = (int)cs.size();
    ClosestPointToRays closest;
    for (int i = 0; i < n; ++i)
        closest.add(Vec3d(cs[i].x(), cs[i].y(), cs[i].z()), Vec3d(vs[i].x(), vs[i].y(), vs[i].z()));
    Vec3d centre(0, 0, 0);
    if (!closest.solve(centre))
        centre = Vec3d(0, 0, 0);  // fewer than two rays, or all parallel: start from the lens centre
    ch.centre = V3(centre[0], centre[1], centre[2]);
    // Fit on the directions from the centre to points far along the rays (the start for a point at a
    // typical working distance), so the start is good for a point anywhere along the ray.
    Eigen::MatrixXd M(n, 10), P(n, 2);
    ch.tanMin[0] = ch.tanMin[1] = 1e300;
    ch.tanMax[0] = ch.tanMax[1] = -1e300;
    for (int i = 0; i < n; ++i)
    {
        const double a = vs[i].x() / vs[i].z(), bb = vs[i].y() / vs[i].z();
        M.row(i) = cubicTerms(a, bb).transpose();
        P.row(i) = ps[i].transpose();
        ch.tanMin[0] = std::min(ch.tanMin[0], a);
        ch.tanMax[0] = std::max(ch.tanMax[0], a);
        ch.tanMin[1] = std::min(ch.tanMin[1], bb);
        ch.tanMax[1] = std::max(ch.tanMax[1], bb);
    }
    if (n >= 10)
        ch.poly = M.colPivHouseholderQr().solve(P);
    else
    {
        // Too few valid rays for a fit (a geometry with a tiny field): start at the centre pixel.
        ch.poly.setZero();
        ch.poly.row(0) = ch.centrePixel.transpose();
        ch.tanMin[0] = ch.tanMin[1] = -1;
        ch.tanMax[0] = ch.tanMax[1] = 1;
    }
}

// The trace without derivatives, for setGeometry() (prism_model.cpp).
template bool PrismModelImpl::trace<0>(int, double, double, bool, V3&, V3&, Eigen::Matrix<double, 3, 0>*,
                                       Eigen::Matrix<double, 3, 0>*, TraceFailure*) const;

}  // namespace prism
}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

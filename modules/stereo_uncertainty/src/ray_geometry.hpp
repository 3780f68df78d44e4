// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The geometry of rays (c, v) that the triangulation and the prism's ray aiming share, with one convention:
// the orthonormal basis of the plane perpendicular to a ray, and the least-squares point closest to rays.
#ifndef OPENCV_STEREO_UNCERTAINTY_RAY_GEOMETRY_HPP
#define OPENCV_STEREO_UNCERTAINTY_RAY_GEOMETRY_HPP

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty/models.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

/** Orthonormal basis (the rows e1, e2) of the plane perpendicular to the unit vector v, right-handed with v
(e1 x e2 = v): e1 = normalize(v x a) with a the coordinate axis least aligned with v (well conditioned for
every v), e2 = v x e1. */
inline Matx23d perpendicularBasis(const Vec3d& v)
{
    const double ax = std::abs(v[0]), ay = std::abs(v[1]), az = std::abs(v[2]);
    const Vec3d a = (ax <= ay && ax <= az) ? Vec3d(1, 0, 0) : (ay <= az ? Vec3d(0, 1, 0) : Vec3d(0, 0, 1));
    const Vec3d e1 = normalize(v.cross(a));
    const Vec3d e2 = v.cross(e1);
    return Matx23d(e1[0], e1[1], e1[2], e2[0], e2[1], e2[2]);
}

/** Accumulates the normal equations of the least-squares point x closest to rays (c_i, v_i), unit v_i:
sum_i (I - v_i v_i^T)(x - c_i) = 0, i.e. A x = b with A = sum_i (I - v_i v_i^T), b = sum_i (I - v_i v_i^T) c_i. */
class ClosestPointToRays
{
public:
    void add(const Vec3d& c, const Vec3d& v)
    {
        const Matx33d P = Matx33d::eye() - v * v.t();
        A_ += P;
        b_ += P * c;
    }

    /** The point, or false when it is not determined (fewer than two rays not parallel): the smallest eigenvalue
    of A below 1e-12 of the largest. For two rays at angle theta it is about theta^2/2 (the largest ~2): 1e-12
    means theta below 1.4e-6 rad. */
    bool solve(Vec3d& x) const
    {
        // The largest eigenvalue is at most the trace: smallest > 1e-12 tr decides without it (no acos / cos,
        // a tenth of an unscented transform's time), the same decision as the test against the largest. And
        // smallestEigenvalue() never returns less than its first Newton iterate det / m2 (its iterates only
        // increase): where that passes already, the test passes without the iteration.
        const double tr = trace(A_), m2 = principalMinorSum(A_);
        if (m2 > 0 && determinant(A_) / m2 > 1e-12 * tr)
        {
            x = A_.solve(b_, DECOMP_CHOLESKY);
            return true;
        }
        const double smallest = smallestEigenvalue(A_);
        if (!(smallest > 1e-12 * tr))
        {
            double largest, s;
            extremeEigenvalues(A_, largest, s);
            if (!(smallest > 1e-12 * largest))
                return false;
        }
        x = A_.solve(b_, DECOMP_CHOLESKY);
        return true;
    }

    /** Largest and smallest eigenvalue of a symmetric positive semi-definite 3x3 matrix without an iterative
    decomposition (SVD::compute is most of the cost of a midpoint). The largest from the trigonometric solution
    of the characteristic cubic (accurate where the two largest coincide, as for two rays, since cos is flat at
    the root taken there); the smallest by Newton's method from 0 on det(A - l I) = -l^3 + tr l^2 - m2 l + det,
    which is convex and decreasing on [0, l_min] and so converges monotonically from below, with the relative
    precision of det (not the absolute 1e-16 tr of a decomposition) when l_min is tiny. */
    static void extremeEigenvalues(const Matx33d& A, double& largest, double& smallest)
    {
        const double q = trace(A) / 3;
        const Matx33d B = A - q * Matx33d::eye();
        const double p2 = B.dot(B);  // |A - q I|_F^2
        if (!(p2 > 0))
        {
            largest = smallest = q;  // a multiple of the identity
            return;
        }
        const double p = std::sqrt(p2 / 6);
        const double halfDetB = 0.5 * determinant(B * (1.0 / p));
        const double phi = std::acos(std::min(1.0, std::max(-1.0, halfDetB))) / 3;
        largest = q + 2 * p * std::cos(phi);
        smallest = smallestEigenvalue(A);
    }

    //! The smallest eigenvalue of extremeEigenvalues() (Newton's method on the characteristic polynomial from 0).
    static double smallestEigenvalue(const Matx33d& A)
    {
        const double tr = trace(A);
        const double m2 = principalMinorSum(A);
        const double det = determinant(A);
        double l = 0;
        for (int it = 0; it < 6; ++it)
        {
            const double f = ((-l + tr) * l - m2) * l + det, df = (-3 * l + 2 * tr) * l - m2;
            if (!(df < 0))
                break;
            const double next = l - f / df;
            if (!(next > l))
                break;
            l = next;
        }
        return l;
    }

    //! The sum of the 2x2 principal minors of A (the coefficient m2 of its characteristic polynomial).
    static double principalMinorSum(const Matx33d& A)
    {
        return A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0) + A(0, 0) * A(2, 2) - A(0, 2) * A(2, 0) + A(1, 1) * A(2, 2) -
               A(1, 2) * A(2, 1);
    }

private:
    Matx33d A_ = Matx33d::zeros();
    Vec3d b_ = Vec3d(0, 0, 0);
};

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_RAY_GEOMETRY_HPP

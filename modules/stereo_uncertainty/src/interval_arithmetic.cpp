// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The interval arithmetic of the interval analysis (namespace ia in utility.hpp): outward-rounded intervals
// and affine forms.
#include "precomp.hpp"

namespace cv {
namespace stereo_uncertainty {

namespace ia {

static const double kInf = std::numeric_limits<double>::infinity();

//! One ulp outward: round-to-nearest results are within half an ulp of the exact value.
static inline double down(double x) { return std::nextafter(x, -kInf); }
static inline double up(double x) { return std::nextafter(x, kInf); }

//! [lo, hi] without the checks of the public constructor (callers guarantee lo <= hi, no NaN).
static inline Interval make(double lo, double hi)
{
    Interval r;
    r.lower = lo;
    r.upper = hi;
    return r;
}

Interval::Interval(double lower_, double upper_) : lower(lower_), upper(upper_)
{
    if (std::isnan(lower_) || std::isnan(upper_) || lower_ > upper_)
        CV_Error(Error::StsBadArg, format("ia::Interval: lower must be <= upper and not NaN, got [%g, %g]", lower_, upper_));
}

bool Interval::isBounded() const { return std::isfinite(lower) && std::isfinite(upper); }

Interval Interval::entire() { return make(-kInf, kInf); }

Interval operator+(const Interval& a, const Interval& b) { return make(down(a.lower + b.lower), up(a.upper + b.upper)); }
Interval operator-(const Interval& a, const Interval& b) { return make(down(a.lower - b.upper), up(a.upper - b.lower)); }
Interval operator-(const Interval& a) { return make(-a.upper, -a.lower); }
Interval operator+(const Interval& a, double b) { return a + Interval(b); }
Interval operator*(double a, const Interval& b) { return Interval(a) * b; }

Interval operator*(const Interval& a, const Interval& b)
{
    if (!a.isBounded() || !b.isBounded())
        return Interval::entire();  // avoids 0 * inf; an enclosure all the same
    const double p[4] = {a.lower * b.lower, a.lower * b.upper, a.upper * b.lower, a.upper * b.upper};
    return make(down(*std::min_element(p, p + 4)), up(*std::max_element(p, p + 4)));
}

Interval operator/(const Interval& a, const Interval& b)
{
    if (b.lower <= 0 && b.upper >= 0)
        return Interval::entire();
    return a * make(down(1.0 / b.upper), up(1.0 / b.lower));
}

Interval sqr(const Interval& a)
{
    if (a.lower >= 0)
        return make(std::max(0.0, down(a.lower * a.lower)), up(a.upper * a.upper));
    if (a.upper <= 0)
        return make(std::max(0.0, down(a.upper * a.upper)), up(a.lower * a.lower));
    return make(0.0, up(std::max(a.lower * a.lower, a.upper * a.upper)));
}

Interval sqrt(const Interval& a)
{
    if (a.upper < 0)
        return make(0.0, 0.0);
    const double l = std::max(0.0, a.lower);
    return make(std::max(0.0, down(std::sqrt(l))), up(std::sqrt(a.upper)));
}

Interval abs(const Interval& a)
{
    if (a.lower >= 0)
        return a;
    if (a.upper <= 0)
        return -a;
    return make(0.0, std::max(-a.lower, a.upper));
}

Interval acos(const Interval& a)
{
    const double l = std::min(1.0, std::max(-1.0, a.lower)), h = std::min(1.0, std::max(-1.0, a.upper));
    const double pi = up(CV_PI);
    return make(std::max(0.0, down(down(std::acos(h)))), std::min(pi, up(up(std::acos(l)))));
}

Interval atan2(const Interval& y, const Interval& x)
{
    if (!(y.lower >= 0))
        CV_Error(Error::StsBadArg, format("ia::atan2: y must be >= 0 (an angle in [0, pi]), got [%g, %g]", y.lower, y.upper));
    const double pi = up(CV_PI);
    if (y.lower == 0 && x.lower <= 0 && x.upper >= 0)
        return make(0.0, pi);  // the box contains the origin: every direction of the half plane
    // The box does not contain the origin and lies in the closed upper half plane: its angular extent seen from
    // the origin is below pi and attained at corners. "+ 0.0" turns a -0 into +0 (atan2(-0, -1) is -pi).
    double lo = kInf, hi = -kInf;
    const double ys[2] = {y.lower + 0.0, y.upper + 0.0}, xs[2] = {x.lower, x.upper};
    for (double yy : ys)
        for (double xx : xs)
        {
            const double t = std::atan2(yy, xx);
            lo = std::min(lo, t);
            hi = std::max(hi, t);
        }
    return make(std::max(0.0, down(down(lo))), std::min(pi, up(up(hi))));
}

// Affine forms: the rounding of each computed entry is at most half an ulp, i.e. eps/2 relative; err adds
// eps * (|center| + sum |coeffs|), a bound on all of them.
static const double kEps = std::numeric_limits<double>::epsilon();

static double magnitude(const AffineForm& a)
{
    double s = std::abs(a.center);
    for (double c : a.coeffs)
        s += std::abs(c);
    return s;
}

static AffineForm combine(const AffineForm& a, double sa, const AffineForm& b, double sb)
{
    AffineForm r;
    r.center = sa * a.center + sb * b.center;
    r.coeffs.assign(std::max(a.coeffs.size(), b.coeffs.size()), 0.0);
    for (size_t j = 0; j < r.coeffs.size(); ++j)
        r.coeffs[j] = sa * (j < a.coeffs.size() ? a.coeffs[j] : 0.0) + sb * (j < b.coeffs.size() ? b.coeffs[j] : 0.0);
    // |sa|, |sb| are 0 or 1 here or exact scalings; two roundings per entry (product and sum) at most.
    r.err = std::abs(sa) * a.err + std::abs(sb) * b.err + 2 * kEps * magnitude(r);
    r.err = up(r.err);
    return r;
}

AffineForm operator+(const AffineForm& a, const AffineForm& b) { return combine(a, 1.0, b, 1.0); }
AffineForm operator-(const AffineForm& a, const AffineForm& b) { return combine(a, 1.0, b, -1.0); }
AffineForm operator-(const AffineForm& a) { return combine(a, -1.0, AffineForm(), 0.0); }
AffineForm operator*(double s, const AffineForm& a) { return combine(a, s, AffineForm(), 0.0); }

Interval AffineForm::range() const
{
    double R = 0;
    for (double c : coeffs)
        R += std::abs(c);
    // The computed sum of n terms is within n eps of the exact one.
    R = up(R * (1 + (coeffs.size() + 1) * kEps) + err);
    return make(down(center - R), up(center + R));
}

}  // namespace ia

}  // namespace stereo_uncertainty
}  // namespace cv

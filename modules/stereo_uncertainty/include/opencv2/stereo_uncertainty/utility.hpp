// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_UTILITY_HPP
#define OPENCV_STEREO_UNCERTAINTY_UTILITY_HPP

#include <vector>

#include "opencv2/core.hpp"

namespace cv {
namespace stereo_uncertainty {

//! @addtogroup stereo_uncertainty_utility
//! @{

/** @brief Quantile of the chi-squared distribution with `dof` degrees of freedom (Boost.Math).
@throws cv::Exception StsOutOfRange unless 0 < probability < 1 and dof >= 1. */
CV_EXPORTS_W double chiSquaredQuantile(double probability, int dof);

/** @brief Quantile of the standard normal distribution (Boost.Math): z with Phi(z) = probability.
@throws cv::Exception StsOutOfRange unless 0 < probability < 1. */
CV_EXPORTS_W double normalQuantile(double probability);

/** @brief Interval arithmetic (Moore 1966), the tool of the interval analysis of @cite Gorevoy2018 (end of
section 2), with affine forms for the linear part of a measurement's formula.

The interval methods of MeasurementPropagator describe the confidence region of the M points by decorrelated
variables e_j in [-1, 1] (see ANALYSIS_INTERVAL): every point coordinate is then an exact affine form
y_i = c_i + sum_j a_ij e_j. A measurement's Measurement::intervalValue() evaluates its formula on these forms:
linear operations on affine forms are exact (so a difference of two correlated points keeps its correlation:
this is how the decorrelating transform is "carried into the formula of r"), and the non-linear operations are
done in interval arithmetic on the forms' ranges.

**Dependency problem.** Interval arithmetic treats every occurrence of a variable as independent: x - x over
[0, 1] gives [-1, 1], not 0, and sqr(x) + sqr(y) of two intervals that share e_j is wider than the true range.
The enclosures are rigorous but not tight. The built-in measurements reduce the problem by forming the
differences of points exactly (affine) before any non-linear operation; what remains (the coupling of the
components of those differences) makes the bounds conservative: at least as wide as the exact range over the
box, which is at least as wide as the exact range over the ellipsoid (ANALYSIS_ELLIPSOID).

**Rounding.** Every operation rounds its bounds outward by one unit in the last place (two for acos and
atan2), so the enclosures hold in floating point too (the C library's sqrt is correctly rounded, acos and
atan2 are accurate to about one ulp).
 */
namespace ia {

/** @brief A closed interval [lower, upper] of real numbers (lower <= upper; lower = -inf or upper = +inf for
unbounded ones), named as the probability interval cv::stereo_uncertainty::Interval.
Constructing from a double gives the point interval; the arithmetic operators and functions below return an
enclosure of the set {f(x, y) : x in X, y in Y}. */
struct CV_EXPORTS Interval
{
    double lower;  //!< lower bound (may be -inf)
    double upper;  //!< upper bound (may be +inf)
    //! [0, 0].
    Interval() : lower(0), upper(0) {}
    //! The point interval [v, v] (explicit: a double never turns into an interval silently).
    explicit Interval(double v) : lower(v), upper(v) {}
    //! [lower_, upper_]. @throws cv::Exception (StsBadArg) when lower_ > upper_ or a bound is NaN.
    Interval(double lower_, double upper_);
    //! The midpoint (lower + upper) / 2.
    double mid() const { return 0.5 * (lower + upper); }
    //! upper - lower.
    double width() const { return upper - lower; }
    //! lower <= v <= upper.
    bool contains(double v) const { return lower <= v && v <= upper; }
    //! Both bounds finite.
    bool isBounded() const;
    //! (-inf, +inf).
    static Interval entire();
};

//! [a.lower + b.lower, a.upper + b.upper].
CV_EXPORTS Interval operator+(const Interval& a, const Interval& b);
//! [a.lower - b.upper, a.upper - b.lower].
CV_EXPORTS Interval operator-(const Interval& a, const Interval& b);
//! [-a.upper, -a.lower].
CV_EXPORTS Interval operator-(const Interval& a);
//! The smallest and largest of the four products of bounds; entire() if a factor is unbounded.
CV_EXPORTS Interval operator*(const Interval& a, const Interval& b);
//! Division; a divisor interval that contains 0 gives entire() (no finite enclosure).
CV_EXPORTS Interval operator/(const Interval& a, const Interval& b);
//! a + [b, b].
CV_EXPORTS Interval operator+(const Interval& a, double b);
//! [a, a] * b.
CV_EXPORTS Interval operator*(double a, const Interval& b);
//! x^2: {x^2 : x in a}, tighter than a * a when a contains 0 (no dependency problem).
CV_EXPORTS Interval sqr(const Interval& a);
//! sqrt of the part of a that is >= 0 (a sum of squares may dip below 0 only by rounding); [0, 0] if upper < 0.
CV_EXPORTS Interval sqrt(const Interval& a);
//! {|x| : x in a}.
CV_EXPORTS Interval abs(const Interval& a);
//! acos of a clipped to [-1, 1], in [0, pi] (rad).
CV_EXPORTS Interval acos(const Interval& a);
/** The angle atan2(y, x) (rad) of the points of the box x times y, for y.lower >= 0 (the upper half plane, as for
an angle between two vectors: y = |u x v|, x = u.v): a sub-interval of [0, pi]; [0, pi] when the box contains
the origin. @throws cv::Exception (StsBadArg) when y.lower < 0. */
CV_EXPORTS Interval atan2(const Interval& y, const Interval& x);

/** @brief An affine form x = center + sum_j coeffs[j] e_j + [-err, err], each e_j in [-1, 1] (shared by all
forms of one evaluation). Linear operations are exact in the e_j (err collects rounding); range() gives the
exact interval of the form over the box. */
struct CV_EXPORTS AffineForm
{
    //! The constant 0.
    AffineForm() : center(0), err(0) {}
    //! The constant c (no e_j).
    explicit AffineForm(double c) : center(c), err(0) {}
    double center;               //!< the value at e = 0
    std::vector<double> coeffs;  //!< coefficient of e_j (missing trailing entries are 0)
    double err;  //!< >= 0: a bound on the accumulated rounding error
    //! [center - sum |coeffs| - err, center + sum |coeffs| + err], rounded outward.
    Interval range() const;
};

//! Exact sum (coefficient-wise).
CV_EXPORTS AffineForm operator+(const AffineForm& a, const AffineForm& b);
//! Exact difference: the shared e_j cancel (x - x is 0).
CV_EXPORTS AffineForm operator-(const AffineForm& a, const AffineForm& b);
//! Exact negation.
CV_EXPORTS AffineForm operator-(const AffineForm& a);
//! Exact scaling.
CV_EXPORTS AffineForm operator*(double s, const AffineForm& a);

}  // namespace ia

/** @brief A file that appears under its name only when it is complete.

Whatever is written is written to temporaryName(), a new file in the same directory as the file (so that the
rename stays on one file system); commit() renames it to the file name, replacing an existing file as a whole.
If the object is destroyed without commit() (an error while writing, an exception), the temporary file is
removed: a failure never leaves a half-written file or a temporary file behind, and an existing file is either
kept or replaced. writeCalibration() and the command-line tool write every output this way.
@code
cv::stereo_uncertainty::AtomicFileWriter out("result.yml");
cv::FileStorage fs(out.temporaryName(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
fs << "sigma" << 0.3;
fs.release();
out.commit();
@endcode
 */
class CV_EXPORTS AtomicFileWriter
{
public:
    /** @param filename the file to write.
    @throws cv::Exception (StsError) naming the file when its directory does not exist. */
    explicit AtomicFileWriter(const String& filename);
    //! Removes the temporary file unless commit() succeeded.
    ~AtomicFileWriter();
    //! The file to write to: ".<name>.tmp<random>" in the file's directory.
    const String& temporaryName() const { return tmp_; }
    //! The file name given.
    const String& filename() const { return filename_; }
    /** Renames the temporary file to the file name.
    @throws cv::Exception (StsError) naming the file when the rename fails (the temporary file is removed). */
    void commit();

private:
    AtomicFileWriter(const AtomicFileWriter&);
    AtomicFileWriter& operator=(const AtomicFileWriter&);
    String filename_, tmp_;
    bool committed_;
};

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_UTILITY_HPP

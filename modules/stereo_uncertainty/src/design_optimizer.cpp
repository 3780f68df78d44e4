// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// DesignOptimizer: the bounded multi-start simplex (cv::DownhillSolver) and the exhaustive grid search of
// a design criterion.
#include "precomp.hpp"
#include "opencv2/stereo_uncertainty/design.hpp"
#include "design_internal.hpp"

#include <deque>
#include <limits>
#include <map>

namespace cv {
namespace stereo_uncertainty {

DesignOptimizer::Params::Params() : numStarts(3), criteria(TermCriteria::MAX_ITER + TermCriteria::EPS, 40, 1e-4) {}

namespace {

/** The value the simplex minimizes for an infeasible design, in units of the best start's criterion:
10^3 (1 + violation). Any design 1000 times worse than the start is of no interest, and the violation term
makes the penalty decrease towards the feasible region. */
const double kPenalty = 1e3;
//! Initial simplex step in t (rad): about a quarter of each range, as x = lo + (hi - lo)(1 + sin t)/2.
const double kInitialStep = 0.6;
//! The polishing run restarts from the best point with this fraction of kInitialStep.
const double kPolishFraction = 0.1;
//! Sensitivity steps and the "at a bound" test, relative to each variable's range.
const double kRelativeStep = 1e-3;

//! The i-th point (i >= 1) of the Halton sequence in [0, 1)^n (bases 2, 3, 5, ...).
std::vector<double> halton(int i, int n)
{
    static const int primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
    std::vector<double> h(n);
    for (int d = 0; d < n; ++d)
    {
        const int b = primes[d % 16];
        double f = 1, r = 0;
        for (int k = i; k > 0; k /= b)
        {
            f /= b;
            r += f * (k % b);
        }
        h[d] = r;
    }
    return h;
}

/** A design study over the varied variables: evaluations by value, the bounded transform, the best feasible
design seen, and the tally of violations. Not thread-safe (one per optimize() call). */
class Study
{
public:
    explicit Study(const DesignProblem& p) : setup_(p.start, p.volumePoints, p.criterion, p.errors)
    {
        const Ptr<SystemDesign>& start = p.start;
        n_ = (int)p.variables.size();
        if (n_ < 1)
            CV_Error(Error::StsBadArg, "problem.variables must name at least one variable to vary");
        if (p.lower.size() != p.variables.size() || p.upper.size() != p.variables.size())
            CV_Error(Error::StsBadSize, format("problem.lower and problem.upper must have one bound per variable (%d), got "
                                               "%d and %d", n_, (int)p.lower.size(), (int)p.upper.size()));
        start->getVariables(base_);
        const std::vector<String> units = start->variableUnits();
        for (int i = 0; i < n_; ++i)
        {
            const String& name = p.variables[i];
            const int idx = start->variableIndex(name);
            for (int k = 0; k < i; ++k)
                if (index_[k] == idx)
                    CV_Error(Error::StsBadArg, "problem.variables: '" + name + "' is given twice");
            if (!start->isContinuous(idx))
                CV_Error(Error::StsBadArg, "problem.variables: '" + name + "' takes whole values only and cannot be varied; "
                                           "set it in the start design");
            const double lo = p.lower[i], hi = p.upper[i];
            if (!std::isfinite(lo) || !std::isfinite(hi))
                CV_Error(Error::StsBadArg, format("the bounds of '%s' must be finite, got [%g, %g]", name.c_str(), lo, hi));
            if (!(lo < hi))
                CV_Error(Error::StsBadArg, format("the bounds of '%s' are inverted or empty: lower %g must be below upper %g",
                                                  name.c_str(), lo, hi));
            index_.push_back(idx);
            lo_.push_back(lo);
            hi_.push_back(hi);
            units_.push_back(units[idx]);
        }
        names_ = p.variables;
    }

    int dims() const { return n_; }
    double lo(int i) const { return lo_[i]; }
    double hi(int i) const { return hi_[i]; }
    const detail::DesignSetup& setup() const { return setup_; }
    int evaluations() const { return evaluations_; }
    bool hasFeasible() const { return bestIndex_ >= 0; }

    std::vector<double> startValues() const
    {
        std::vector<double> x(n_);
        for (int i = 0; i < n_; ++i)
            x[i] = base_.at<double>(index_[i]);
        return x;
    }

    Ptr<SystemDesign> designAt(const std::vector<double>& x) const
    {
        Mat v = base_.clone();
        for (int i = 0; i < n_; ++i)
            v.at<double>(index_[i]) = x[i];
        return setup_.design->withVariables(v);
    }

    /** The evaluation of the design with the varied variables x (cached by value). A value outside a
    variable's own domain (a baseline <= 0 inside the user's bounds) is an invalid geometry. */
    const DesignEvaluation& evaluate(const std::vector<double>& x)
    {
        const auto it = cache_.find(x);
        if (it != cache_.end())
            return evals_[it->second];
        DesignEvaluation e;
        Ptr<SystemDesign> d;
        try
        {
            d = designAt(x);
        }
        catch (const cv::Exception& ex)  // a variable outside its domain (e.g. a baseline <= 0 within the bounds)
        {
            e.violations = DESIGN_INVALID_GEOMETRY;
            e.violation = 2;
            e.reason = "invalid design: " + ex.err;
            e.value = std::numeric_limits<double>::quiet_NaN();
        }
        if (d)
            e = setup_.evaluate(d);
        ++evaluations_;
        for (int bit = 1; bit <= DESIGN_ESTIMATE_FAILED; bit <<= 1)
            if (e.violations & bit)
            {
                ++tally_[bit];
                if (firstReason_[bit].empty())
                    firstReason_[bit] = e.reason;
            }
        evals_.push_back(e);
        points_.push_back(x);
        cache_[x] = (int)evals_.size() - 1;
        if (e.violations == DESIGN_FEASIBLE &&
            (bestIndex_ < 0 || e.value < evals_[bestIndex_].value))
            bestIndex_ = (int)evals_.size() - 1;
        return evals_.back();
    }

    const std::vector<double>& bestPoint() const { return points_[bestIndex_]; }
    const DesignEvaluation& bestEvaluation() const { return evals_[bestIndex_]; }

    //! x from the unbounded t, and back.
    double toX(int i, double t) const { return lo_[i] + (hi_[i] - lo_[i]) * 0.5 * (1 + std::sin(t)); }
    double toT(int i, double x) const
    {
        const double s = 2 * (x - lo_[i]) / (hi_[i] - lo_[i]) - 1;
        return std::asin(std::max(-1.0, std::min(1.0, s)));
    }
    double clamp(int i, double x) const { return std::max(lo_[i], std::min(hi_[i], x)); }

    //! Why nothing is feasible: the violations found, the most frequent first, each with its first reason.
    String infeasibleMessage() const
    {
        std::vector<std::pair<int, int>> found;
        for (const auto& t : tally_)
            found.emplace_back(-t.second, t.first);
        std::sort(found.begin(), found.end());
        String s = format("no feasible design within the bounds (%d designs tried): ", evaluations_);
        for (size_t k = 0; k < found.size(); ++k)
        {
            const int bit = found[k].second;
            s += (k ? "; " : "") + format("%s in %d", designViolationNames(bit).c_str(), -found[k].first) + " (first: " +
                 firstReason_.at(bit) + ")";
        }
        return s;
    }

    const std::vector<String>& names() const { return names_; }

private:
    detail::DesignSetup setup_;
    int n_ = 0;
    Mat base_;
    std::vector<int> index_;
    std::vector<double> lo_, hi_;
    std::vector<String> names_, units_;
    std::map<std::vector<double>, int> cache_;
    std::deque<DesignEvaluation> evals_;  // a deque: evaluate() returns references that stay valid
    std::vector<std::vector<double>> points_;
    int bestIndex_ = -1, evaluations_ = 0;
    std::map<int, int> tally_;
    std::map<int, String> firstReason_;
};

//! The function the simplex minimizes, of t: the normalized criterion, or the penalty.
class Objective CV_FINAL : public MinProblemSolver::Function
{
public:
    Objective(Study* study, double scale) : study_(study), scale_(scale) {}
    int getDims() const CV_OVERRIDE { return study_->dims(); }
    double calc(const double* t) const CV_OVERRIDE
    {
        std::vector<double> x(study_->dims());
        for (int i = 0; i < study_->dims(); ++i)
            x[i] = study_->toX(i, t[i]);
        const DesignEvaluation& e = study_->evaluate(x);
        return e.violations == DESIGN_FEASIBLE ? e.value / scale_ : kPenalty * (1 + e.violation);
    }

private:
    Study* study_;  // not owned
    double scale_;
};

void simplexFrom(Study& study, double scale, const std::vector<double>& x0, double step, const TermCriteria& criteria)
{
    const int n = study.dims();
    Mat t(1, n, CV_64F);
    for (int i = 0; i < n; ++i)
        t.at<double>(i) = study.toT(i, x0[i]);
    const Ptr<DownhillSolver> solver =
        DownhillSolver::create(makePtr<Objective>(&study, scale), Mat(1, n, CV_64F, Scalar(step)), criteria);
    solver->minimize(t);
}

//! The result fields shared by optimize() and gridSearch().
DesignResult resultOf(Study& study, const DesignEvaluation& before)
{
    DesignResult r;
    r.before = before;
    if (!study.hasFeasible())
    {
        r.feasible = false;
        r.message = study.infeasibleMessage();
        r.design = study.setup().design;
        r.values = study.startValues();
        r.after = before;
        return r;
    }
    r.feasible = true;
    r.values = study.bestPoint();
    r.design = study.designAt(r.values);
    r.after = study.bestEvaluation();
    return r;
}

class DesignOptimizerImpl CV_FINAL : public DesignOptimizer
{
public:
    explicit DesignOptimizerImpl(const Params& p) : p_(p)
    {
        if (p.numStarts < 1)
            CV_Error(Error::StsOutOfRange, format("params.numStarts must be >= 1, got %d", p.numStarts));
        if (p.criteria.type != TermCriteria::MAX_ITER + TermCriteria::EPS || !(p.criteria.maxCount > 0) ||
            !(p.criteria.epsilon > 0))
            CV_Error(Error::StsOutOfRange, "params.criteria must be TermCriteria(MAX_ITER + EPS, maxCount > 0, epsilon > 0), "
                                           "as cv::DownhillSolver requires");
    }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.DesignOptimizer"; }
    Params getParams() const CV_OVERRIDE { return p_; }

    DesignResult optimize(const DesignProblem& problem) const CV_OVERRIDE
    {
        if (!problem.start)
            CV_Error(Error::StsNullPtr, "problem.start must not be null");
        Study study(problem);
        const int n = study.dims();
        const DesignEvaluation before = study.setup().evaluate(problem.start);

        // 1. The starts: the start design clamped into the box, then Halton points.
        std::vector<std::vector<double>> starts;
        std::vector<double> x0 = study.startValues();
        for (int i = 0; i < n; ++i)
            x0[i] = study.clamp(i, x0[i]);
        starts.push_back(x0);
        for (int k = 1; k < p_.numStarts; ++k)
        {
            const std::vector<double> h = halton(k, n);
            std::vector<double> x(n);
            for (int i = 0; i < n; ++i)
                x[i] = study.lo(i) + (study.hi(i) - study.lo(i)) * h[i];
            starts.push_back(x);
        }
        std::vector<std::vector<double>> feasibleStarts;
        for (const std::vector<double>& x : starts)
            if (study.evaluate(x).violations == DESIGN_FEASIBLE)
                feasibleStarts.push_back(x);
        if (feasibleStarts.empty())
            probeLattice(study, feasibleStarts);
        if (feasibleStarts.empty())
            return resultOf(study, before);

        // 2. The simplex from every feasible start, then a polishing run from the best point.
        const double scale = study.bestEvaluation().value > 0 ? study.bestEvaluation().value : 1.0;
        for (const std::vector<double>& x : feasibleStarts)
            simplexFrom(study, scale, x, kInitialStep, p_.criteria);
        simplexFrom(study, scale, study.bestPoint(), kInitialStep * kPolishFraction, p_.criteria);

        DesignResult r = resultOf(study, before);
        sensitivities(study, r);
        r.numEvaluations = study.evaluations() + 1;  // + before
        return r;
    }

    DesignResult gridSearch(const DesignProblem& problem, const std::vector<int>& counts,
                            OutputArray gridValues) const CV_OVERRIDE
    {
        if (!problem.start)
            CV_Error(Error::StsNullPtr, "problem.start must not be null");
        Study study(problem);
        const int n = study.dims();
        if ((int)counts.size() != n)
            CV_Error(Error::StsBadSize, format("counts must have one entry per variable (%d), got %d", n, (int)counts.size()));
        double total = 1;
        for (int i = 0; i < n; ++i)
        {
            if (counts[i] < 2)
                CV_Error(Error::StsOutOfRange, format("counts[%d] must be >= 2, got %d", i, counts[i]));
            total *= counts[i];
        }
        if (total > 1e6)
            CV_Error(Error::StsOutOfRange, format("the grid has %g designs, more than 10^6", total));
        const DesignEvaluation before = study.setup().evaluate(problem.start);
        std::vector<int> sizes(counts);
        if (n == 1)
            sizes.push_back(1);
        Mat values((int)sizes.size(), sizes.data(), CV_64F);
        double* out = values.ptr<double>();
        std::vector<int> idx(n, 0);
        for (int cell = 0; cell < (int)total; ++cell)
        {
            std::vector<double> x(n);
            for (int i = 0; i < n; ++i)
                x[i] = study.lo(i) + (study.hi(i) - study.lo(i)) * idx[i] / (counts[i] - 1);
            const DesignEvaluation& e = study.evaluate(x);
            out[cell] = e.violations == DESIGN_FEASIBLE ? e.value : std::numeric_limits<double>::quiet_NaN();
            for (int i = n - 1; i >= 0; --i)  // the last variable fastest: row-major
            {
                if (++idx[i] < counts[i])
                    break;
                idx[i] = 0;
            }
        }
        if (gridValues.needed())
            values.copyTo(gridValues);
        DesignResult r = resultOf(study, before);
        r.numEvaluations = study.evaluations() + 1;
        return r;
    }

private:
    //! No start is feasible: a lattice of 5 values per variable (3 beyond 4 variables), at most 3^8.
    static void probeLattice(Study& study, std::vector<std::vector<double>>& feasible)
    {
        const int n = study.dims();
        const int m = n <= 4 ? 5 : 3;
        if (n > 8)
            return;
        int total = 1;
        for (int i = 0; i < n; ++i)
            total *= m;
        for (int cell = 0; cell < total; ++cell)
        {
            std::vector<double> x(n);
            for (int i = 0, c = cell; i < n; ++i, c /= m)
                x[i] = study.lo(i) + (study.hi(i) - study.lo(i)) * (c % m) / (m - 1);
            if (study.evaluate(x).violations == DESIGN_FEASIBLE)
                feasible.push_back(x);
        }
        if (feasible.size() > 1)  // start from the best one only
        {
            feasible.clear();
            feasible.push_back(study.bestPoint());
        }
    }

    //! d criterion / d x_i at the optimum, and the constraints it lies on.
    static void sensitivities(Study& study, DesignResult& r)
    {
        const int n = study.dims();
        const std::vector<double> x = r.values;
        const double f = r.after.value;
        int crossed = 0;
        for (int i = 0; i < n; ++i)
        {
            const double range = study.hi(i) - study.lo(i), h = kRelativeStep * range;
            const String& name = study.names()[i];
            if (x[i] - study.lo(i) <= h)
                r.activeConstraints.push_back(format("%s>=%g", name.c_str(), study.lo(i)));
            if (study.hi(i) - x[i] <= h)
                r.activeConstraints.push_back(format("%s<=%g", name.c_str(), study.hi(i)));
            double fp = std::numeric_limits<double>::quiet_NaN(), fm = fp, hp = 0, hm = 0;
            std::vector<double> xp = x, xm = x;
            xp[i] = std::min(study.hi(i), x[i] + h);
            xm[i] = std::max(study.lo(i), x[i] - h);
            if (xp[i] > x[i])
            {
                const DesignEvaluation& e = study.evaluate(xp);
                crossed |= e.violations;
                if (e.violations == DESIGN_FEASIBLE)
                {
                    fp = e.value;
                    hp = xp[i] - x[i];
                }
            }
            if (xm[i] < x[i])
            {
                const DesignEvaluation& e = study.evaluate(xm);
                crossed |= e.violations;
                if (e.violations == DESIGN_FEASIBLE)
                {
                    fm = e.value;
                    hm = x[i] - xm[i];
                }
            }
            double d = std::numeric_limits<double>::quiet_NaN();
            if (hp > 0 && hm > 0)
                d = (fp - fm) / (hp + hm);
            else if (hp > 0)
                d = (fp - f) / hp;
            else if (hm > 0)
                d = (f - fm) / hm;
            r.sensitivities.push_back(d);
        }
        for (int bit = 1; bit <= DESIGN_ESTIMATE_FAILED; bit <<= 1)
            if (crossed & bit)
                r.activeConstraints.push_back(designViolationNames(bit));
    }

    Params p_;
};

}  // namespace

Ptr<DesignOptimizer> DesignOptimizer::create(const DesignOptimizer::Params& params)
{
    return makePtr<DesignOptimizerImpl>(params);
}

}  // namespace stereo_uncertainty
}  // namespace cv

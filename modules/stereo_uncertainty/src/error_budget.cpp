// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The error budget: the linearized variance split by input group, and the sensitivities, from the
// linearization's dx^/dp and dx^/dk (detail::linearizePointSet, the same as LinearizationPropagator's).
#include "precomp.hpp"
#include "opencv2/stereo_uncertainty/budget.hpp"
#include "array_utils.hpp"
#include "point_set_problem.hpp"

namespace cv {
namespace stereo_uncertainty {

namespace {

//! The group name and the unit of calibration parameter `name` of a model (see ErrorBudget).
void classifyParam(const ImageFormationModel& model, const String& name, String& group, String& unit)
{
    const size_t dot = name.rfind('.');
    const String field = dot == String::npos ? name : name.substr(dot + 1);
    const String prefix = dot == String::npos ? String() : name.substr(0, dot);
    auto is = [&](std::initializer_list<const char*> list) {
        for (const char* s : list)
            if (field == s)
                return true;
        return false;
    };
    if (dynamic_cast<const PinholeRigModel*>(&model))
    {
        if (is({"fx", "fy", "cx", "cy", "skew"})) { group = prefix + ".intrinsics"; unit = "px"; }
        else if (is({"rx", "ry", "rz"})) { group = prefix + ".pose"; unit = "mrad"; }
        else if (is({"tx", "ty", "tz"})) { group = prefix + ".pose"; unit = "mm"; }
        else if (is({"taux", "tauy"})) { group = prefix + ".distortion"; unit = "mrad"; }
        else { group = prefix + ".distortion"; unit = "1"; }
        return;
    }
    if (dynamic_cast<const PrismModel*>(&model))
    {
        if (is({"fx", "fy", "cx", "cy", "skew"})) { group = "intrinsics"; unit = "px"; }
        else if (is({"k1", "k2"})) { group = "distortion"; unit = "1"; }
        else if (field == "n_g") { group = "glass_index"; unit = "1"; }
        else if (prefix == "lensFromWorld") { group = "lens_from_world"; unit = is({"rx", "ry", "rz"}) ? "mrad" : "mm"; }
        else { group = prefix; unit = field == "d" ? "mm" : "mrad"; }  // plane<a>.view<b>.{angle_x, angle_y, d}
        return;
    }
    group = "calibration";
    unit = "1";
}

int groupIndex(std::vector<String>& groups, const String& name)
{
    for (size_t g = 0; g < groups.size(); ++g)
        if (groups[g] == name)
            return (int)g;
    groups.push_back(name);
    return (int)groups.size() - 1;
}

}  // namespace

ErrorBudget computeErrorBudget(const Ptr<Triangulator>& triangulator, InputArray worldPoints, const InputErrors& errors,
                               const Ptr<Measurement>& measurement)
{
    if (!triangulator)
        CV_Error(Error::StsNullPtr, "triangulator must not be null");
    const Ptr<ImageFormationModel> model = triangulator->getModel();
    const int N = model->numViews(), np = model->numParams();
    const Mat X = detail::toPointMatrix(worldPoints, 3, "worldPoints");
    const int M = X.rows;
    if (M < 1)
        CV_Error(Error::StsBadSize, "worldPoints must hold at least one point (M x 3, mm)");
    if (measurement && !measurement->acceptsNumPoints(M))
        CV_Error(Error::StsBadSize, format("worldPoints: the measurement '%s' does not take %d points",
                                           measurement->kind().c_str(), M));
    ErrorBudget b;
    // The true image points.
    Mat P(M, 2 * N, CV_64F);
    for (int j = 0; j < M; ++j)
        for (int view = 0; view < N; ++view)
        {
            Vec2d q;
            const int st = model->projectPoint(view, Vec3d(X.at<double>(j, 0), X.at<double>(j, 1), X.at<double>(j, 2)), q);
            if (st != STATUS_OK)
            {
                b.status = st;
                return b;
            }
            P.at<double>(j, 2 * view) = q[0];
            P.at<double>(j, 2 * view + 1) = q[1];
        }

    // dx^/dp and dx^/dk for every parameter: a zero Sigma_k (when none is given) makes the linearization compute
    // dx^/dk without adding any variance.
    const bool hasParamCov = !errors.paramCov.empty();
    InputErrors e = errors;
    if (!hasParamCov)
        e.paramCov = Mat::zeros(np, np, CV_64F);
    const detail::PointSetProblem prob(triangulator, P, e);
    b.status = prob.status();
    if (b.status != STATUS_OK)
        return b;
    Mat A, B;
    b.status = detail::linearizePointSet(prob, A, B);
    if (b.status != STATUS_OK)
        return b;
    Mat S;
    hconcat(A, B, S);  // 3M x (2NM + np): d points / d (p, k)
    if (measurement)
    {
        double r = 0;
        Mat grad;
        b.status = measurement->evaluate(prob.nominal(), r, grad);
        if (b.status != STATUS_OK)
            return b;
        S = grad.reshape(1, 1) * S;
        b.outputs = {measurement->kind()};
        b.outputUnit = measurement->unit();
    }
    else
    {
        for (int j = 0; j < M; ++j)
            for (const char* c : {"x", "y", "z"})
                b.outputs.push_back(M == 1 ? String(c) : format("point%d.%s", j, c));
        b.outputUnit = "mm";
    }
    const int d = S.rows, n2 = 2 * N * M, I = n2 + np;

    // The inputs, their units, groups and covariance diag(Sigma_p, Sigma_k).
    for (int view = 0; view < N; ++view)
        b.groups.push_back(format("view%d.image", view));
    std::vector<double> toUnit(I, 1.0);  // d/d(input unit) = d/d(input) * toUnit
    for (int c = 0; c < n2; ++c)
    {
        const int j = c / (2 * N), view = (c % (2 * N)) / 2;
        const char* axis = c % 2 ? "v" : "u";
        b.inputs.push_back(M == 1 ? format("view%d.%s", view, axis) : format("point%d.view%d.%s", j, view, axis));
        b.inputUnits.push_back("px");
        b.inputGroups.push_back(view);
    }
    const std::vector<String> names = model->paramNames();
    for (int i = 0; i < np; ++i)
    {
        String group, unit;
        classifyParam(*model, names[i], group, unit);
        b.inputs.push_back(names[i]);
        b.inputUnits.push_back(unit);
        b.inputGroups.push_back(hasParamCov ? groupIndex(b.groups, group) : -1);
        if (unit == "mrad")
            toUnit[n2 + i] = 1e-3;
    }
    Mat cov = Mat::zeros(I, I, CV_64F);
    prob.covP().copyTo(cov(Rect(0, 0, n2, n2)));
    if (hasParamCov)
        prob.covK().copyTo(cov(Rect(n2, n2, np, np)));

    // sigma_a^2 = sum_ij S_ai cov_ij S_aj, split into the groups' own terms and the cross-group terms.
    const int G = (int)b.groups.size();
    b.total = Mat::zeros(1, d, CV_64F);
    b.variances = Mat::zeros(G, d, CV_64F);
    b.correlation = Mat::zeros(1, d, CV_64F);
    for (int a = 0; a < d; ++a)
        for (int i = 0; i < I; ++i)
            for (int j = 0; j < I; ++j)
            {
                const double c = cov.at<double>(i, j);
                if (c == 0)
                    continue;
                const double t = S.at<double>(a, i) * c * S.at<double>(a, j);
                b.total.at<double>(a) += t;
                const int gi = b.inputGroups[i], gj = b.inputGroups[j];
                if (gi == gj)
                    b.variances.at<double>(gi, a) += t;
                else
                    b.correlation.at<double>(a) += t;
            }
    b.shares = Mat::zeros(G, d, CV_64F);
    for (int g = 0; g < G; ++g)
        for (int a = 0; a < d; ++a)
            if (b.total.at<double>(a) > 0)
                b.shares.at<double>(g, a) = b.variances.at<double>(g, a) / b.total.at<double>(a);
    b.inputSigmas.create(I, 1, CV_64F);
    b.sensitivities.create(I, d, CV_64F);
    for (int i = 0; i < I; ++i)
    {
        b.inputSigmas.at<double>(i) = std::sqrt(std::max(0.0, cov.at<double>(i, i))) / toUnit[i];
        for (int a = 0; a < d; ++a)
            b.sensitivities.at<double>(i, a) = S.at<double>(a, i) * toUnit[i];
    }
    return b;
}

}  // namespace stereo_uncertainty
}  // namespace cv

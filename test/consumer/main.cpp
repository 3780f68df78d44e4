// Triangulates a projected point of the built-in paper rig through the installed library.
#include <cmath>
#include <iostream>

#include "opencv2/stereo_uncertainty.hpp"

int main()
{
    using namespace cv::stereo_uncertainty;
    const cv::Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const cv::Vec3d X(100, -50, 2000);
    double p[4];
    for (int v = 0; v < 2; ++v)
    {
        cv::Vec2d q;
        rig->projectPoint(v, X, q);
        p[2 * v] = q[0];
        p[2 * v + 1] = q[1];
    }
    cv::Vec3d x;
    const int st = Triangulator::create(rig)->triangulatePoint(p, x);
    std::cout << "status " << statusName(st) << ", error " << cv::norm(x - X) << " mm" << std::endl;
    return st == STATUS_OK && cv::norm(x - X) < 1e-6 ? 0 : 1;
}

%YAML:1.0
---
# An example calibration uncertainty for the built-in prism endoscope (paper_endoscope.yml), for
# `--calib-cov samples/data/paper_endoscope_calib_std.yml`: one standard deviation per parameter, in the order of
# param_names. 0.1% of the focal lengths (0.91 px), 0.5 px on the principal point, 1e-3 on k1, 1e-4 on the glass
# index, 0.1 mrad on the tilt of every prism face and 1 um on its offset; 0 on skew, k2 and the lens pose (the
# world frame is the lens's by definition).
param_names: [ fx, fy, cx, cy, skew, k1, k2, n_g, plane1.view0.angle_x, plane1.view0.angle_y, plane1.view0.d,
    plane1.view1.angle_x, plane1.view1.angle_y, plane1.view1.d, plane2.view0.angle_x, plane2.view0.angle_y,
    plane2.view0.d, plane2.view1.angle_x, plane2.view1.angle_y, plane2.view1.d, lensFromWorld.rx, lensFromWorld.ry,
    lensFromWorld.rz, lensFromWorld.tx, lensFromWorld.ty, lensFromWorld.tz ]
calibration_std_deviations: [ 0.91, 0.91, 0.5, 0.5, 0., 1.0e-3, 0., 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-3, 1.0e-4, 1.0e-4,
    1.0e-3, 1.0e-4, 1.0e-4, 1.0e-3, 1.0e-4, 1.0e-4, 1.0e-3, 0., 0., 0., 0., 0., 0. ]

%YAML:1.0
---
# The canonical prism endoscope of the stereo_uncertainty specification (PrismModel::Geometry()),
# written from PrismModel::create() by cv::FileStorage (exact values). Lengths in mm, pixels in px;
# the format is documented with PrismModel in opencv2/stereo_uncertainty/models.hpp.
model: prism
image_width: 1920
image_height: 1080
u_split: 960.
camera:
   fx: 910.
   fy: 910.
   cx: 960.
   cy: 540.
   skew: 0.
   k1: 5.0000000000000003e-02
   k2: 0.
glass_index: 1.5167999999999999e+00
view0:
   plane1:
      normal: [ 0., 0., 1. ]
      d: 8.0000000000000004e-01
   plane2:
      normal: [ -6.1566147532565818e-01, 0., 7.8801075360672201e-01 ]
      d: 1.8124247332954604e+00
view1:
   plane1:
      normal: [ 0., 0., 1. ]
      d: 8.0000000000000004e-01
   plane2:
      normal: [ 6.1566147532565818e-01, 0., 7.8801075360672201e-01 ]
      d: 1.8124247332954604e+00
lens_from_world:
   rvec: [ 0., 0., 0. ]
   tvec: [ 0., 0., 0. ]

<?xml version="1.0"?>
<opencv_storage>
<!-- Calibration of the stereo_uncertainty module (cv::stereo_uncertainty::readCalibration). -->
<!-- Format: see opencv2/stereo_uncertainty/io.hpp and samples/data/README.md. -->
<model>prism</model>
<image_width>1920</image_width>
<image_height>1080</image_height>
<u_split>960.</u_split>
<camera>
  <fx>910.</fx>
  <fy>910.</fy>
  <cx>960.</cx>
  <cy>540.</cy>
  <skew>0.</skew>
  <k1>5.0000000000000003e-02</k1>
  <k2>0.</k2></camera>
<glass_index>1.5167999999999999e+00</glass_index>
<view0>
  <plane1>
    <normal>
      0. 0. 1.</normal>
    <d>8.0000000000000004e-01</d></plane1>
  <plane2>
    <normal>
      -6.1566147532565818e-01 0. 7.8801075360672201e-01</normal>
    <d>1.8124247332954604e+00</d></plane2></view0>
<view1>
  <plane1>
    <normal>
      0. 0. 1.</normal>
    <d>8.0000000000000004e-01</d></plane1>
  <plane2>
    <normal>
      6.1566147532565818e-01 0. 7.8801075360672201e-01</normal>
    <d>1.8124247332954604e+00</d></plane2></view1>
<lens_from_world>
  <rvec>
    0. 0. 0.</rvec>
  <tvec>
    0. 0. 0.</tvec></lens_from_world>
</opencv_storage>

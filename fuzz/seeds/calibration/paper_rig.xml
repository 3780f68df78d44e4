<?xml version="1.0"?>
<opencv_storage>
<!-- Calibration of the stereo_uncertainty module (cv::stereo_uncertainty::readCalibration). -->
<!-- Format: see opencv2/stereo_uncertainty/io.hpp and samples/data/README.md. -->
<model>pinhole_rig</model>
<views>
  <_>
    <image_width>1600</image_width>
    <image_height>1200</image_height>
    <camera_matrix type_id="opencv-matrix">
      <rows>3</rows>
      <cols>3</cols>
      <dt>d</dt>
      <data>
        4.1666666666666670e+03 0. 800. 0. 4.1666666666666670e+03 600. 0.
        0. 1.</data></camera_matrix>
    <distortion_coefficients type_id="opencv-matrix">
      <rows>1</rows>
      <cols>5</cols>
      <dt>d</dt>
      <data>
        1.0000000000000001e-01 0. 0. 0. 0.</data></distortion_coefficients>
    <rotation type_id="opencv-matrix">
      <rows>3</rows>
      <cols>3</cols>
      <dt>d</dt>
      <data>
        1. 0. 0. 0. 1. 0. 0. 0. 1.</data></rotation>
    <translation type_id="opencv-matrix">
      <rows>3</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        0. 0. 0.</data></translation></_>
  <_>
    <image_width>1600</image_width>
    <image_height>1200</image_height>
    <camera_matrix type_id="opencv-matrix">
      <rows>3</rows>
      <cols>3</cols>
      <dt>d</dt>
      <data>
        4.1666666666666670e+03 0. 800. 0. 4.1666666666666670e+03 600. 0.
        0. 1.</data></camera_matrix>
    <distortion_coefficients type_id="opencv-matrix">
      <rows>1</rows>
      <cols>5</cols>
      <dt>d</dt>
      <data>
        1.0000000000000001e-01 0. 0. 0. 0.</data></distortion_coefficients>
    <rotation type_id="opencv-matrix">
      <rows>3</rows>
      <cols>3</cols>
      <dt>d</dt>
      <data>
        9.9500416527802571e-01 0. 9.9833416646828696e-02 0. 1. 0.
        -9.9833416646828696e-02 0. 9.9500416527802571e-01</data></rotation>
    <translation type_id="opencv-matrix">
      <rows>3</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        -1.9900083305560517e+02 0. 1.9966683329365630e+01</data></translation></_></views>
<param_names>
  view0.fx view0.fy view0.cx view0.cy view0.skew view0.k1 view0.k2
  view0.p1 view0.p2 view0.k3 view0.rx view0.ry view0.rz view0.tx
  view0.ty view0.tz view1.fx view1.fy view1.cx view1.cy view1.skew
  view1.k1 view1.k2 view1.p1 view1.p2 view1.k3 view1.rx view1.ry
  view1.rz view1.tx view1.ty view1.tz</param_names>
<calibration_std_deviations type_id="opencv-matrix">
  <rows>32</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    4.1666666666666670e+00 4.1666666666666670e+00 5.0000000000000000e-01
    5.0000000000000000e-01 0. 1.0000000000000000e-03 0. 0. 0. 0. 0. 0.
    0. 0. 0. 0. 4.1666666666666670e+00 4.1666666666666670e+00
    5.0000000000000000e-01 5.0000000000000000e-01 0.
    1.0000000000000000e-03 0. 0. 0. 0. 1.0000000000000000e-04
    1.0000000000000000e-04 1.0000000000000000e-04 1.0000000000000001e-01
    1.0000000000000001e-01 1.0000000000000001e-01</data></calibration_std_deviations>
<image_point_sigma>1.</image_point_sigma>
</opencv_storage>

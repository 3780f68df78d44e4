<?xml version="1.0"?>
<opencv_storage>
<M1 type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    5.3398796380650958e+02 0. 3.2838647585005106e+02 0.
    5.2871083157153271e+02 2.3684273091163661e+02 0. 0. 1.</data></M1>
<D1 type_id="opencv-matrix">
  <rows>1</rows>
  <cols>14</cols>
  <dt>d</dt>
  <data>
    -2.5896589390138514e-01 -1.2618469097199228e-01 0. 0. 0. 0. 0.
    -3.9963518566107836e-01 0. 0. 0. 0. 0. 0.</data></D1>
<M2 type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    5.3398796380650958e+02 0. 3.1377033113431543e+02 0.
    5.2871083157153271e+02 2.4187045688686715e+02 0. 0. 1.</data></M2>
<D2 type_id="opencv-matrix">
  <rows>1</rows>
  <cols>14</cols>
  <dt>d</dt>
  <data>
    -2.6296220864784459e-01 -1.2154427583632851e-02 0. 0. 0. 0. 0.
    -1.9510545644086949e-01 0. 0. 0. 0. 0. 0.</data></D2>
</opencv_storage>

cam0:
  T_cam_imu:
  - [1, 0, 0, -0]
  - [0, 1.6130327925673114e-16, -1, -0]
  - [0, 1, 1.6130327925673114e-16, -0]
  - [0, 0, 0, 1]
  camera_model: pinhole
  distortion_coeffs: [0.0, 0.0, 0.0, 0.0]
  distortion_model: radtan
  intrinsics: [275, 275, 320, 240]
  resolution: [640, 480]
  rostopic: /cam0/image_raw
  timeshift_cam_imu: 0.0

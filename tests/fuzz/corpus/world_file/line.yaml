robot_radius: 0.15
limits: {max_wheel_speed: 1.5, max_wheel_accel: 3.0, track_width: 0.3}
robots:
  - {id: 0, pose: [0, 0, 0]}
  - {id: 1, target: 0, pose: [-0.5, 0, 0]}
  - {id: 2, target: 1, pose: [-1.0, 0, 0]}

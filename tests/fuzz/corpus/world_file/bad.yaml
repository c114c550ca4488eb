robot_radius: -1
limits: {max_wheel_speed: .nan, wheels: 2}
robots:
  - {id: 0, pose: [0, 0]}
  - {id: 0, target: 5, pose: [a, 0, 0], colour: red}
extra: 1

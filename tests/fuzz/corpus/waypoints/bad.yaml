points: [[0, 0], [1], [.inf, 2], [x, y]]
speed: 2

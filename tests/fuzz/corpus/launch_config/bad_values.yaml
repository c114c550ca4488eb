domain: 300
world: {mode: warp, rate_hz: -1, dt: 0, colour: red}
leader: {profile: circle, radius: 0, waypoints: missing.yaml}
followers:
  gap_s: -0.5
  list:
    - {id: 1, target: 1}
    - {id: 1, controller: 9z}

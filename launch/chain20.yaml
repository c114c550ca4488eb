# Twenty robots, 21 processes: the leader drives a circle of radius 8 m at 1 m/s and 19
# followers form one chain behind it (follower i tracks i - 1, controller 2c). Lockstep,
# so the run is exact and repeatable; on 2 cores it goes at about real time.
#
#   build/launch/twr-convoy run launch/chain20.yaml
domain: 44
world:
  mode: lockstep
  dt: 0.001
  duration_s: 30
  scenario: line
  line_spacing_m: 0.5
leader:
  profile: circle
  speed: 1.0
  radius: 8.0
followers:
  count: 19
  controller: 2c
  gap_s: 0.5
  d0: 0.5
grace_s: 5
output:
  dir: out/chain20
# What `twr-convoy test launch/chain20.yaml` checks: no two of the twenty within 0.3 m
# (checked while the run goes), the loop latency bounded in lockstep, no child fails.
expect:
  closest_approach_m: {min: 0.3, during: true}
  loop_p99_us: 100000
  no_child_failed: true

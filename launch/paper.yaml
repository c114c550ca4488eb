# The paper's section IV, live: the leader B drives the S of eq. (32) from (0, 0, 0 deg),
# one follower A starts at (-0.5, 1, 90 deg) and tracks B itself (no gap, no standstill
# distance) with controller 2c, in lockstep at dt = 1 ms for 2 pi s. The recording
# (out/paper/world.csv) equals `twr-sim --offline --scenario paper` byte for byte.
#
#   build/launch/twr-convoy run launch/paper.yaml
domain: 42
world:
  mode: lockstep
  dt: 0.001
  duration_s: 6.283
  scenario: paper
leader:
  profile: paper
followers:
  count: 1
  controller: 2c
  gap_s: 0
  d0: 0
output:
  dir: out/paper
# What `twr-convoy test launch/paper.yaml` checks: follower A converges onto B (the paper's
# point robots meet by design, so there is no closest-approach check), no child fails.
expect:
  converged_within_s: 6
  no_child_failed: true

# The main job: a 4-robot convoy (leader + 3 followers) on a figure-eight in real time at
# 200 Hz, watched on the live dashboard (q ends the run), summary at the end.
#
#   scripts/convoy            (installs, builds, then runs this)
#   build/launch/twr-convoy run launch/demo.yaml
domain: 41
world:
  mode: realtime
  rate_hz: 200
  duration_s: 120
  scenario: line
  line_spacing_m: 0.5
leader:
  profile: figure8
  speed: 0.8
  radius: 2.5
followers:
  count: 3
  controller: 2c
  gap_s: 0.5
  d0: 0.5
monitor:
  dashboard: true
output:
  dir: out/demo
# What `twr-convoy test launch/demo.yaml` checks: the followers converge, no two robots
# within 0.3 m (checked while the run goes), no child fails.
expect:
  converged_within_s: 20
  closest_approach_m: {min: 0.3, during: true}
  no_child_failed: true

# Five robots in real time: the leader drives a figure-eight of radius 3 m at 1 m/s and
# four followers, each tracking the one ahead with controller 2c, keep a 0.5 s time headway
# plus 0.5 m. The world steps at 200 Hz against the wall clock; the dashboard shows the
# convoy live (q ends the run early).
#
#   build/launch/twr-convoy run launch/figure8.yaml
domain: 43
world:
  mode: realtime
  rate_hz: 200
  duration_s: 40
  scenario: line
  line_spacing_m: 0.5
leader:
  profile: figure8
  speed: 1.0
  radius: 3.0
followers:
  count: 4
  controller: 2c
  gap_s: 0.5
  d0: 0.5
monitor:
  dashboard: true
output:
  dir: out/figure8
# What `twr-convoy test launch/figure8.yaml` checks (docs/testing-convoys.md): every follower
# converges onto its true reference and stays within 10 cm of it, no two robots come
# within 0.3 m (checked while the run goes), the loop latency stays bounded, no child fails.
expect:
  converged_within_s: 20
  max_error_m: 0.1
  closest_approach_m: {min: 0.3, during: true}
  loop_p99_us: 50000
  no_child_failed: true

# Stop and go in real time: the leader drives 4 s at 1 m/s, stops for 2 s, and again;
# four followers brake and start behind it. Followers are listed one by one: number 3
# runs the globally stable corrected-Kanayama law (GAS set 3c) instead of 2c, so its
# gap and error can be compared with its neighbours' on the dashboard or in the summary.
#
#   build/launch/twr-convoy run launch/stop_and_go.yaml
domain: 45
world:
  mode: realtime
  rate_hz: 200
  duration_s: 30
  scenario: line
  line_spacing_m: 0.5
leader:
  profile: stop-and-go
  speed: 1.0
  args: ["--go-s", "4", "--stop-s", "2"]
followers:
  controller: 2c
  gap_s: 0.5
  d0: 0.5
  list:
    - {id: 1}
    - {id: 2}
    - {id: 3, controller: 3c}
    - {id: 4}
output:
  dir: out/stop_and_go
# What `twr-convoy test launch/stop_and_go.yaml` checks: no two robots within 0.3 m
# (checked while the run goes), every follower converges, no child fails.
expect:
  converged_within_s: 20
  closest_approach_m: {min: 0.3, during: true}
  no_child_failed: true

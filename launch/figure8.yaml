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

world: {mode: lockstep, dt: 0.001, duration_s: 2, scenario: paper}
leader: {profile: paper}
followers: {count: 2, controller: 3c, gap_s: 0, d0: 0}
monitor: {dashboard: false}
output: {dir: out/fuzz, summary: out/fuzz/s.json}
grace_s: 1
force: true

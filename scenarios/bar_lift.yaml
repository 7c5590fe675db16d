# The seed's bar lift (D6.4 Fig. 6): a long bar lies across both wrists, unsecured; lifting it
# 0.25 m keeps the closure constraint and both palms facing down the whole way. STOMP-New,
# 10 s limit per run, 10 seeded runs; each run executed in the simulation (about 5 s of physics).
task: plan
plan:
  protocol: bar
  planner: stomp_new
  time_limit_s: 10.0
  execute: true
protocol: trials
trials: 10
seed: 1

# The seed's Table I (D6.4 §4.1, Humanoids 2018 Table I): both hands lifted 0.30 m in free space,
# 50 runs without and 50 with the kinematic closure constraint, STOMP-New, 10 s limit per run.
# report.md's per-instance table is Table I: success rate and runtime mean ± std per condition
# ("free", "closure").
task: plan
plan:
  protocol: table1
  planner: stomp_new
  time_limit_s: 10.0
protocol: trials
trials: 100
seed: 1

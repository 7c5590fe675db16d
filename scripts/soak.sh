#!/usr/bin/env bash
# Soak: TRIALS (default 500) trials of scenarios/ci_cans.yaml in one `dualpick run` process with
# JOBS (default 2) workers, its resident memory, open files and threads sampled every second
# against the trials done, and the GL and MuJoCo render contexts alive after each trial (the run's
# progress lines). Writes OUT/samples.csv and OUT/soak.json (default OUT: build/soak); fails when
# the resident memory grows more than 5 % from trial 50 to the end, or the open files, threads or
# live contexts grow. Usage: scripts/soak.sh [TRIALS]   (BIN=dualpick binary, JOBS, OUT)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${BIN:-$root/build/eval/dualpick}"
trials="${1:-500}"
out="${OUT:-$root/build/soak}"
[ -x "$bin" ] || { echo "soak: no dualpick at $bin (scripts/build.sh builds it)" >&2; exit 1; }
[ "$trials" -gt 60 ] || { echo "soak: TRIALS must be above 60 (the first 50 warm up), is $trials" >&2; exit 1; }
rm -rf "$out"
mkdir -p "$out"
sed "s/^trials: .*/trials: $trials/" "$root/scenarios/ci_cans.yaml" >"$out/soak.yaml"
"$bin" run "$out/soak.yaml" --jobs "${JOBS:-2}" --out "$out/run" >"$out/run.log" 2>&1 &
pid=$!
echo "trials,rss_kb,open_files,threads" >"$out/samples.csv"
while status="$(cat "/proc/$pid/status" 2>/dev/null)"; do
  rss="$(awk '/^VmRSS/ {print $2}' <<<"$status")"
  threads="$(awk '/^Threads/ {print $2}' <<<"$status")"
  files="$(ls "/proc/$pid/fd" 2>/dev/null | wc -l)"
  done_trials=0
  [ -f "$out/run/trials.jsonl" ] && done_trials="$(wc -l <"$out/run/trials.jsonl")"
  [ -n "$rss" ] && echo "$done_trials,$rss,$files,$threads" >>"$out/samples.csv"
  sleep 1
done
wait "$pid" || { echo "soak: dualpick run failed:" >&2; tail -5 "$out/run.log" >&2; exit 1; }
/usr/bin/python3 - "$out" "$trials" "$("$bin" --version)" <<'PY'
import csv, json, re, sys
out, trials, commit = sys.argv[1], int(sys.argv[2]), sys.argv[3]
rows = [{k: int(v) for k, v in r.items()} for r in csv.DictReader(open(out + "/samples.csv"))]
warm = [r for r in rows if r["trials"] >= 50]
if len(warm) < 2:
    sys.exit("soak: too few samples after trial 50 (%d)" % len(warm))
first, last = warm[0], warm[-1]
# The contexts alive after each trial, from the progress lines "N/M trials, ...; GL contexts A live
# (B made), render contexts C live (D made)".
gl = [tuple(int(g) for g in m.groups()) for m in re.finditer(
    r"\] (\d+)/\d+ trials, .*?GL contexts (\d+) live \((\d+) made\), render contexts (\d+) live \((\d+) made\)",
    open(out + "/run.log").read())]
gl_warm = [g for g in gl if g[0] >= 50]
if len(gl_warm) < 2:
    sys.exit("soak: too few progress lines with context counts after trial 50 (%d)" % len(gl_warm))
peak = max(r["rss_kb"] for r in warm)
report = {
    "provenance": {"command": "scripts/soak.sh %d" % trials, "commit": commit},
    "trials": trials,
    "samples": len(rows),
    "rss_mb_at_trial_50": first["rss_kb"] / 1024, "rss_mb_at_end": last["rss_kb"] / 1024,
    "rss_mb_peak_after_50": peak / 1024,
    "rss_growth": last["rss_kb"] / first["rss_kb"] - 1.0,
    "open_files": [min(r["open_files"] for r in warm), max(r["open_files"] for r in warm)],
    "threads": [min(r["threads"] for r in warm), max(r["threads"] for r in warm)],
    "gl_contexts_live": [min(g[1] for g in gl_warm), max(g[1] for g in gl_warm)],
    "gl_contexts_made": gl[-1][2],
    "render_contexts_live": [min(g[3] for g in gl_warm), max(g[3] for g in gl_warm)],
    "render_contexts_made": gl[-1][4],
    "trials_succeeded": sum(json.loads(l)["success"] for l in open(out + "/run/trials.jsonl")),
}
json.dump(report, open(out + "/soak.json", "w"), indent=2)
print(json.dumps(report, indent=2))
bad = []
if report["rss_growth"] > 0.05: bad.append("resident memory grew %.1f %% from trial 50" % (100 * report["rss_growth"]))
if last["open_files"] > first["open_files"]: bad.append("open files %d -> %d" % (first["open_files"], last["open_files"]))
if last["threads"] > first["threads"]: bad.append("threads %d -> %d" % (first["threads"], last["threads"]))
for name, i in (("GL contexts", 1), ("render contexts", 3)):
    if gl_warm[-1][i] > gl_warm[0][i]: bad.append("%s alive %d -> %d" % (name, gl_warm[0][i], gl_warm[-1][i]))
if bad: sys.exit("soak: " + "; ".join(bad))
print("soak: flat")
PY

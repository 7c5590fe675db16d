#!/usr/bin/env bash
# Regenerates every result file the READMEs publish (results/), then the READMEs' results tables.
#
#   scripts/reproduce.sh            the full run: rewrites results/ and the READMEs' tables
#                                   (results/reproduce.json has the last run's time per step)
#   scripts/reproduce.sh --quick    a reduced run of every step (under 10 minutes on 2 cores) into
#                                   build/results-quick/ (results/ is not touched) and prints its tables
#   --out DIR                       write the results there instead
#   --jobs J                        pick trials at once (default: the machine's cores)
#
# Every JSON it writes names the command, the commit and the date that made it ("provenance");
# a run folder's summary.json and report.md do so for its trials and plots. The benchmarks time
# themselves: leave the machine otherwise idle. Each step's log goes to build/reproduce-logs/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
quick=0
out=""
jobs="$(nproc)"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --out) out="$2"; shift ;;
    --jobs) jobs="$2"; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "reproduce.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[ -n "$out" ] || { [ "$quick" = 1 ] && out="$root/build/results-quick" || out="$root/results"; }
mkdir -p "$out"
out="$(cd "$out" && pwd)"
# Inside the project the commands (and so the files' provenance) name the folder relatively.
case "$out/" in "$root/"*) out="${out#"$root/"}" ;; esac

"$root/scripts/build.sh"
cd "$root"
bin="$root/build/eval/dualpick"
assets="$root/../shared/assets"
logs="$root/build/reproduce-logs"
mkdir -p "$logs"
start=$(date +%s)

steps=()  # "NAME SECONDS", for OUT/reproduce.json
step() {  # step NAME COMMAND...: runs it, its output in build/reproduce-logs/NAME.log
  local name="$1" t0
  shift
  t0=$(date +%s)
  printf '[reproduce] %-34s ' "$name"
  if "$@" >"$logs/$name.log" 2>&1; then
    echo "$(( $(date +%s) - t0 )) s"
    steps+=("$name $(( $(date +%s) - t0 ))")
  else
    echo "FAILED (exit $?), the end of $logs/$name.log:"
    tail -20 "$logs/$name.log"
    exit 1
  fi
}
pick() {  # pick NAME SCENARIO [ARGS...]: a fresh batch into OUT/picks/NAME
  local name="$1" scenario="$2"
  shift 2
  rm -rf "$out/picks/$name"
  "$bin" run "$scenario" --jobs "$jobs" --out "$out/picks/$name" "$@"
}

if [ "$quick" = 1 ]; then
  sim=(--steps 2000 --frames 5 --repeats 1); ik=(--poses 100); col=(--configurations 200)
  trajopt=(--runs 3 --time-limit 2); transfer=(--folds 1 --real-views 1); perception=(--frames 12 --real-frames 1)
  perception_region=(--frames 12)
  trials=(--trials 3); sampling=(--instances 2 --samples 6); learning=(--instances 2 --samples 6); ral=(--instances 4 --samples 6)
  reach=(--instances 1 --x 0.8 1.0 0.1 --y -0.1 0.1 0.1 --yaws 0 1.5708)
else
  sim=(); ik=(); col=(); trajopt=(); transfer=(); perception=(); perception_region=(); trials=(); sampling=(); learning=(); ral=(); reach=()
fi

mkdir -p "$out"/{foundation,collision,trajopt,grasp_transfer,grasp_learning,perception,picks,reach,reference,auto_frame}
[ "$out" = results ] || cp "$root/results/reference/seed_papers.json" "$out/reference/"

step bench_sim "$bin" bench sim "${sim[@]}" --json "$out/foundation/bench_sim.json"
step bench_ik "$bin" bench ik "${ik[@]}" --json "$out/foundation/bench_ik.json"
step bench_collision "$bin" bench collision "${col[@]}" --json "$out/collision/bench_collision.json"
for protocol in table1 reach bar; do
  step "bench_trajopt_$protocol" "$bin" bench trajopt --protocol "$protocol" "${trajopt[@]}" \
    --json "$out/trajopt/$protocol.json"
done
for category in watering_can drill; do
  step "bench_grasp_transfer_$category" "$bin" bench grasp-transfer --category "$category" \
    --scenario "scenarios/${category}_sim.yaml" "${transfer[@]}" --json "$out/grasp_transfer/$category.json"
done
# The ring of views: the test split, each can or drill seen from eight directions round it.
for category in watering_can drill; do
  step "bench_grasp_transfer_ring_$category" "$bin" bench grasp-transfer --category "$category" --test-only \
    --views-per-instance "$([ "$quick" = 1 ] && echo 2 || echo 8)" --real-views 0 --json "$out/grasp_transfer/ring_$category.json"
done
for category in watering_can drill spray_bottle; do
  step "bench_grasp_sampling_$category" "$bin" bench grasp-sampling --category "$category" --jobs "$jobs" \
    "${sampling[@]}" --json "$out/grasp_learning/sampling_$category.json"
done
# The learning as a report only: the committed shape spaces keep the families' grasps.
step train_grasps_watering_can "$bin" train grasps --category watering_can --jobs "$jobs" --no-retrain \
  "${learning[@]}" --out build/reproduce-learning/watering_can
cp build/reproduce-learning/watering_can/report.json "$out/grasp_learning/learning_watering_can.json"
for category in spray_bottle drill; do
  step "bench_ral_table1_$category" "$bin" bench ral-table1 --category "$category" --jobs "$jobs" "${ral[@]}" \
    --json "$out/grasp_learning/ral_table1_$category.json"
done
for category in watering_can drill; do
  step "bench_reach_$category" "$bin" bench reach --category "$category" --scenario "scenarios/${category}_sim.yaml" \
    --jobs "$jobs" "${reach[@]}" --json "$out/reach/$category.json" --png "$out/reach/$category.png"
done
step bench_perception "$bin" bench perception "${perception[@]}" --json "$out/perception/bench_perception.json"
for scenario in watering_can_table drill_table; do  # perception where the table scenarios pick
  step "bench_perception_$scenario" "$bin" bench perception --scenario "scenarios/$scenario.yaml" \
    "${perception_region[@]}" --real-frames 0 --json "$out/perception/$scenario.json"
done
for category in watering_can drill; do  # a mesh file's frame found against the shape space
  step "bench_auto_frame_$category" "$bin" bench auto-frame --category "$category" --json "$out/auto_frame/$category.json"
  step "bench_auto_frame_${category}_unit" "$bin" bench auto-frame --category "$category" --scale-range 0.0001 1 \
    --json "$out/auto_frame/${category}_unit_searched.json"
done
step demo "$bin" demo --no-video --out build/reproduce-demo
cp build/reproduce-demo/summary.json "$out/foundation/demo_summary.json"

for scenario in scenarios/*.yaml; do
  name="$(basename "$scenario" .yaml)"
  grep -qE '^(task|category):' "$scenario" || continue  # demo_motion.yaml is the demo's waypoints
  if grep -q '^meshes:' "$scenario" && [ ! -d "$assets/objects" ]; then
    echo "[reproduce] $name: skipped, it imports meshes from $assets/objects, which is absent"
    continue
  fi
  step "run_$name" pick "$name" "$scenario" "${trials[@]}"
done

# A category trained from files (the cans' meshes), picked before and after learning its grasps.
step user_category scripts/user_category.sh "$out/user_category" --jobs "$jobs" $([ "$quick" = 1 ] && echo --quick)

write_timing() {  # OUT/reproduce.json: each step's seconds, with the provenance of the run
  local file="$out/reproduce.json" sep="" s
  {
    printf '{\n  "provenance": {"command": "scripts/reproduce.sh%s", "commit": "%s", "date": "%s"},\n' \
      "$([ "$quick" = 1 ] && echo " --quick")" "$("$bin" --version)" "$(date -u +%Y-%m-%dT%H:%M:%SZ)"
    printf '  "machine": "%s cores, %s",\n' "$(nproc)" "$(lscpu | sed -n 's/^Model name: *//p' | head -1)"
    printf '  "jobs": %s,\n  "steps": [' "$jobs"
    for s in "${steps[@]}"; do
      printf '%s\n    {"name": "%s", "seconds": %s}' "$sep" "${s% *}" "${s##* }"
      sep=","
    done
    printf '\n  ],\n  "total_s": %s\n}\n' "$(( $(date +%s) - start ))"
  } >"$file"
}

if [ "$out" = results ]; then
  step video "$bin" video scenarios/watering_can_sim.yaml --trial 0 -o "$root/build/reproduce-trial0.mp4"
  # The README's picture: trial 0 of the can scenario during its hold, the can lifted.
  step picture ffmpeg -y -loglevel error -sseof -1.5 -i "$root/build/reproduce-trial0.mp4" -frames:v 1 \
    -vf scale=480:-1 "$root/docs/trial.png"
  write_timing
  step readme "$bin" report readme --root "$root"
else
  write_timing
  "$bin" report tables --results "$out" >"$out/TABLES.md"
  echo "[reproduce] tables: $out/TABLES.md"
fi
echo "[reproduce] done in $(( ($(date +%s) - start) / 60 )) min $(( ($(date +%s) - start) % 60 )) s: $out"

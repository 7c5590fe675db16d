#!/usr/bin/env bash
# dualpick video and bench grasp-execution --videos: the filmed trial is the batch's trial, a
# trial number out of range is refused and writes nothing, the execution half writes its video.
# Usage: video_test.sh DUALPICK
source "$(dirname "$0")/one_cell.sh"
bin="$1"

"$bin" run "$tmp/one.yaml" --out "$tmp/a" >"$tmp/a.log" 2>&1 || fail "run exited non-zero: $(tail -3 "$tmp/a.log")"

# dualpick video: one trial of the batch again, filmed; its record is the batch's trial 0.
"$bin" video "$tmp/one.yaml" --trial 0 -o "$tmp/trial0.mp4" >"$tmp/video.json" 2>"$tmp/video.log" ||
  fail "video exited non-zero: $(tail -3 "$tmp/video.log")"
[ -s "$tmp/trial0.mp4" ] || fail "video wrote no mp4"
grep '"trial":0,' "$tmp/a/trials.jsonl" >"$tmp/trial0.jsonl"
grep '^{' "$tmp/video.json" >"$tmp/video_record.jsonl"
[ "$(strip "$tmp/video_record.jsonl")" = "$(strip "$tmp/trial0.jsonl")" ] || fail "the filmed trial differs from the batch's trial 0"
if "$bin" video "$tmp/one.yaml" --trial 2 -o "$tmp/x.mp4" >"$tmp/err.log" 2>&1; then fail "video --trial 2 (of 2) exited 0"; fi
grep -q -- "--trial 2" "$tmp/err.log" || fail "video --trial 2 (of 2): no error naming it: $(cat "$tmp/err.log")"
[ ! -e "$tmp/x.mp4" ] || fail "video --trial 2 wrote a file"

# The execution half alone (bench grasp-execution): one cell, ground-truth control poses,
# with its labelled video; the summary line names the count.
"$bin" bench grasp-execution "$tmp/one.yaml" --grasps true --videos "$tmp/gx" >"$tmp/gx.log" 2>&1 ||
  fail "bench grasp-execution exited non-zero: $(tail -3 "$tmp/gx.log")"
grep -qE 'true grasps: [01]/1 succeeded' "$tmp/gx.log" || fail "bench grasp-execution printed no summary: $(tail -3 "$tmp/gx.log")"
[ -s "$tmp/gx/drill_test_00_0_true.mp4" ] || fail "bench grasp-execution wrote no video"

finish

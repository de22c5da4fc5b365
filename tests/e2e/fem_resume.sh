#!/usr/bin/env bash
# End-to-end: `crushband fem` stopped by SIGINT and, resumed, by SIGTERM exits 130 and 143 with
# "interrupted" and a checkpoint; resumed to the end it writes the curve of an uninterrupted run
# bit for bit (every value is printed with 17 digits, so equal text is equal doubles) and a pvd
# that runs on from the checkpoint's entries. A checkpoint with flipped bytes, or one whose
# scene.toml was edited, is refused with exit 2.
set -euo pipefail
exe=$1 cases=$2 out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The coarse notched specimen through yield, first damage, a step cut and a step growth: 47 steps.
scene=("$cases/bentheim_notched.toml" --set fem.element_size=2.0e-3 --set loading.final_strain=0.0085)
fail() { echo "$1"; cat "$out"/*.log; exit 1; }
rows() { [ -f "$out/run/curve.csv" ] && echo $(($(wc -l < "$out/run/curve.csv") - 1)) || echo 0; }

"$exe" fem "${scene[@]}" --out "$out/reference" --no-figures > "$out/reference.log" 2>&1

# Starts a run in the background, sends the signal once the curve has `after` rows, and checks
# the exit code, the message and the checkpoint.
stop_with() {
  local signal=$1 code=$2 after=$3; shift 3
  "$exe" fem "$@" --no-figures > "$out/$signal.log" 2>&1 &
  local pid=$!
  until [ "$(rows)" -ge "$after" ]; do
    kill -0 $pid 2> /dev/null || fail "the run ended before SIG$signal"
    sleep 0.05
  done
  kill -"$signal" $pid
  local rc=0
  wait $pid || rc=$?
  [ "$rc" -eq "$code" ] || fail "SIG$signal: exit $rc, not $code"
  grep -q '^interrupted: ' "$out/$signal.log" || fail "SIG$signal: no 'interrupted'"
  ! grep -q '^finished' "$out/$signal.log" || fail "SIG$signal: says finished"
  grep -qF "crushband fem --resume $out/run" "$out/$signal.log" || fail "SIG$signal: no hint how to continue"
  [ -s "$out/run/checkpoint" ] || fail "SIG$signal: no checkpoint"
  echo "ok: SIG$signal stopped the run after $(rows) rows, exit $rc"
}
stop_with INT 130 15 "${scene[@]}" --out "$out/run"
stop_with TERM 143 35 --resume "$out/run"
"$exe" fem --resume "$out/run" --no-figures > "$out/resumed.log" 2>&1 || fail "the resumed run failed"
grep -q '^finished: ' "$out/resumed.log" || fail "the resumed run did not finish"
cmp "$out/reference/curve.csv" "$out/run/curve.csv" ||
  fail "resumed curve differs: $(diff "$out/reference/curve.csv" "$out/run/curve.csv" | head -3)"
echo "ok: twice resumed, the curve equals the uninterrupted one ($(rows) rows)"

# The pvd: increasing γ_a from 0 to the end, every file present.
steps=$(grep -o 'timestep="[^"]*"' "$out/run/solution.pvd" | cut -d'"' -f2 | tr '\n' ' ')
awk -v s="$steps" 'BEGIN { n = split(s, t, " "); for (k = 2; k <= n; ++k) if (t[k] + 0 <= t[k - 1] + 0) exit 1;
                           exit !(t[1] == 0 && t[n] + 0 == 0.0085) }' || fail "pvd time steps: $steps"
for f in $(grep -o 'file="[^"]*"' "$out/run/solution.pvd" | cut -d'"' -f2); do
  [ -s "$out/run/$f" ] || fail "the pvd names $f, which is missing"
done
echo "ok: pvd of $(echo "$steps" | wc -w) entries"

# Refused: flipped bytes in the archive, and a scene.toml edited since the checkpoint.
refused() {
  local what=$1 expected=$2 rc=0 msg
  msg=$("$exe" fem --resume "$out/$what" --no-figures 2>&1) || rc=$?
  [ "$rc" -eq 2 ] || fail "$what checkpoint: exit $rc: $msg"
  echo "$msg" | grep -qF "$expected" || fail "$what checkpoint: unclear message: $msg"
  echo "ok: $what checkpoint refused ($(echo "$msg" | tail -1))"
}
cp -r "$out/run" "$out/corrupted"
size=$(stat -c %s "$out/corrupted/checkpoint")
printf 'CORRUPT!' | dd of="$out/corrupted/checkpoint" bs=1 seek=$((size / 2)) conv=notrunc status=none
refused corrupted "checkpoint: corrupted checkpoint (CRC-32 mismatch)"
cp -r "$out/run" "$out/foreign"
sed -i 's/^confining = .*/confining = -200e6/' "$out/foreign/scene.toml"
refused foreign "checkpoint written for another scene"

#!/usr/bin/env bash
# MPI fits (calib/fit/mpi_pool.hpp), against the serial run of the same binary:
#   1. `mpirun -np 2` and `-np 3` of fits/treloar_fe_block.json (multistart + local fit, real
#      Treloar data through the FE block) give the serial parameters, cost, iteration count and
#      output files to the last bit (the replicated driver takes the same steps on every rank);
#   2. a rank killed (SIGKILL) in the middle of a fit: mpirun stops the job with a non-zero exit
#      and names the rank, and `calib fit --resume` (serial) continues from the checkpoint that
#      rank 0 wrote to the same answer as an uninterrupted run.
# usage: mpi_fit_test.sh CALIB MPIEXEC SOURCE_DIR WORK_DIR
set -euo pipefail
calib=$1 mpiexec=$2 src=$3 work=$4
export OMP_NUM_THREADS=1
# CI runs as root; OpenMPI refuses root unless told (mpirun(1), "--allow-run-as-root").
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
# Top-level value of key $1 in calib's --json output $2 (nlohmann prints doubles round-trip).
untimed() { grep -v -e wall_s -e 'wall time' "$1" | sed -E 's/; [0-9]+(\.[0-9]+)? s\.$/; <time> s./'; }
field() { grep -m1 "^  \"$1\":" "$2" | sed 's/^[^:]*: //; s/,$//'; }

def="$src/fits/treloar_fe_block.json"
"$calib" fit "$def" --out "$work/serial" --json --quiet > "$work/serial.json"
echo "serial: A1 $(field A1 "$work/serial.json") A2 $(field A2 "$work/serial.json") cost $(field cost "$work/serial.json")" \
     "iterations $(field iterations "$work/serial.json") wall $(field wall_s "$work/serial.json") s"
for n in 2 3; do
  "$mpiexec" --oversubscribe -np "$n" "$calib" fit "$def" --out "$work/np$n" --json --quiet > "$work/np$n.json"
  [[ "$(field mpi_ranks "$work/np$n.json")" == "$n" ]] || fail "np $n: the JSON says $(field mpi_ranks "$work/np$n.json") ranks"
  for k in A1 A2 cost iterations converged failed_points; do
    a=$(field "$k" "$work/serial.json") b=$(field "$k" "$work/np$n.json")
    [[ -n "$a" && "$a" == "$b" ]] || fail "np $n: $k = $b, serial $a"
  done
  # The same outputs: everything but the wall times (params.json "wall_s", report.md's
  # "wall time ... s" and the "...; 28.04 s." ending of each stage line).
  for f in params.json report.md tyre.k tyre_abaqus.inp; do
    diff <(untimed "$work/serial/$f") <(untimed "$work/np$n/$f") > "$work/np$n.$f.diff" \
      || fail "np $n: $f differs from the serial one (see $work/np$n.$f.diff)"
  done
  echo "np $n: same A1, A2, cost, iterations and outputs as serial; wall $(field wall_s "$work/np$n.json") s"
done

# 2. Kill rank 1 once rank 0 has checkpointed two iterations, then resume serially.
kdef="$src/tests/fit/mpi/kill_resume.json"
"$calib" fit "$kdef" --out "$work/far_serial" --json --quiet > "$work/far_serial.json"
"$mpiexec" -np 2 "$calib" fit "$kdef" --out "$work/killed" --json --quiet > "$work/killed.out" 2> "$work/killed.err" &
mp=$!
ck="$work/killed/checkpoint.json"
for _ in $(seq 1 1200); do
  if [[ -s "$ck" ]] && grep -q '"iterations": *[2-9]' "$ck"; then break; fi
  sleep 0.05
done
victim=""
for p in $(pgrep -f -- "--out $work/killed" || true); do
  if tr '\0' '\n' < "/proc/$p/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1'; then victim=$p; fi
done
[[ -n "$victim" ]] || { kill "$mp" 2>/dev/null || true; fail "no rank-1 process found to kill (did the fit end already?)"; }
kill -9 "$victim"
set +e
wait "$mp"
rc=$?
set -e
echo "mpirun after SIGKILL of rank 1 (pid $victim): exit $rc; it said:"
sed 's/^/  | /' "$work/killed.err" | head -20
[[ $rc -ne 0 ]] || fail "mpirun exited 0 although rank 1 was killed"
grep -qiE 'rank 1|signal 9|killed' "$work/killed.err" || fail "mpirun's message does not name the dead rank"
[[ -s "$ck" ]] || fail "no checkpoint to resume from"
"$calib" fit "$kdef" --out "$work/killed" --resume --json --quiet > "$work/resumed.json"
for k in A1 A2; do
  a=$(field "$k" "$work/far_serial.json") b=$(field "$k" "$work/resumed.json")
  # Not bit-identical: the resumed Levenberg-Marquardt starts again from the checkpoint's point
  # and trust radius but with fresh internal damping state, so its last steps differ and it
  # stops, by the same tolerances, within a few parameter_tolerance (1e-8) of the other run
  # (measured 3e-8 relative); 1e-6 is far below the parameters' 95 % intervals (~1 %).
  awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; s = a < 0 ? -a : a; exit !(d <= 1e-6 * s) }' \
    || fail "resumed $k = $b, uninterrupted $a"
done
echo "resumed after the kill: A1 $(field A1 "$work/resumed.json") A2 $(field A2 "$work/resumed.json")" \
     "(uninterrupted: $(field A1 "$work/far_serial.json"), $(field A2 "$work/far_serial.json"))"

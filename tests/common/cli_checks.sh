# Shared helpers of the shell end-to-end tests (sourced, not run). The caller sets BIN (the prismcad
# binary) and T (a scratch folder), and `pass=0; fail=0` before the first check.
#   check NAME CONDITION...   counts CONDITION's success in pass, its failure in fail (and says which)
#   run CODE ARGS...          runs "$BIN" ARGS, stdout in $T/out, stderr in $T/err; fails unless it exits CODE
#   out_has TEXT / err_has TEXT   grep the last run's stdout / stderr
#   no_file PATH              PATH does not exist
#   only_files DIR N          DIR holds exactly N entries
check() {
  local name="$1"; shift
  if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $name"; fi
}
run() {
  local want="$1"; shift
  "$BIN" "$@" >"$T/out" 2>"$T/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "exit code $got, expected $want: prismcad $*"; cat "$T/err"; return 1
  fi
}
err_has() { grep -q -- "$1" "$T/err" || { echo "stderr lacks '$1':"; cat "$T/err"; return 1; }; }
out_has() { grep -q -- "$1" "$T/out" || { echo "stdout lacks '$1':"; cat "$T/out"; return 1; }; }
no_file() { [ ! -e "$1" ] || { echo "$1 exists"; return 1; }; }
only_files() { [ "$(ls -A "$1" | wc -l)" -eq "$2" ] || { echo "$1 holds:"; ls -A "$1"; return 1; }; }

# Shared by the bad-input scripts (source it): `expect CODE PATTERN ARGS...`
# runs "$exe" ARGS, requires exit code CODE and PATTERN in its output, counts
# failures in $failures, then calls `after_each ARGS...` if the script defines it.
failures=0
expect() {
    local code=$1 pattern=$2; shift 2
    out=$("$exe" "$@" 2>&1); rc=$?
    if [ "$rc" -ne "$code" ] || ! grep -q -- "$pattern" <<<"$out"; then
        echo "FAIL: $* -> rc=$rc (want $code), output: $out"; failures=$((failures + 1))
    else
        echo "ok:   $* -> rc=$rc: $(grep -m1 -- "$pattern" <<<"$out")"
    fi
    if declare -F after_each >/dev/null; then after_each "$@"; fi
}

#!/bin/sh
# expect_exit.sh CODE REGEX COMMAND [ARGS...]: runs COMMAND and passes only if
# it exits with CODE and its output (stdout and stderr) matches REGEX
# (grep -E). CTest's PASS_REGULAR_EXPRESSION alone ignores the exit status.
code=$1 regex=$2
shift 2
out=$("$@" 2>&1)
rc=$?
printf '%s\n' "$out"
if [ "$rc" -ne "$code" ]; then
  echo "expect_exit: exit status $rc, expected $code" >&2
  exit 1
fi
if ! printf '%s\n' "$out" | grep -Eq -- "$regex"; then
  echo "expect_exit: no line matches: $regex" >&2
  exit 1
fi

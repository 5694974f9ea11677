#!/usr/bin/env bash
# A benchmark's command line: --help prints its usage on stdout and exits 0; BAD_ARGS (a bad number)
# exit 2 with one line on stderr and nothing on stdout, before anything is measured.
#   bench_args_test.sh PROGRAM BAD_ARG...
set -u
prog=$1
shift
name=$(basename "$prog")
err=$(mktemp)
trap 'rm -f "$err"' EXIT

out=$("$prog" --help 2>"$err")
rc=$?
if [ "$rc" -ne 0 ]; then
  echo "FAIL: $name --help exited $rc, not 0: $(cat "$err")"
  exit 1
fi
case $out in
  usage:*) ;;
  *) echo "FAIL: $name --help printed '$out', not its usage"; exit 1 ;;
esac

out=$("$prog" "$@" 2>"$err")
rc=$?
if [ "$rc" -ne 2 ]; then
  echo "FAIL: $name $* exited $rc, not 2: $(cat "$err")"
  exit 1
fi
if [ -n "$out" ]; then
  echo "FAIL: $name $* printed on stdout: $out"
  exit 1
fi
lines=$(wc -l <"$err")
if [ "$lines" -ne 1 ]; then
  echo "FAIL: $name $* wrote $lines lines on stderr, not one:"
  cat "$err"
  exit 1
fi
echo "ok: $name --help; $name $* -> exit 2: $(cat "$err")"

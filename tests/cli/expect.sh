#!/usr/bin/env bash
# Run a command and check its exit code and that its output matches a
# regular expression:  expect.sh CODE REGEX command [args...]
set -u
want_code=$1 pattern=$2
shift 2
output=$("$@" 2>&1)
code=$?
if [ "$code" != "$want_code" ]; then
  printf 'expected exit code %s, got %s from: %s\n%s\n' "$want_code" "$code" "$*" "$output"
  exit 1
fi
if ! grep -Eq -- "$pattern" <<<"$output"; then
  printf 'output of: %s\ndoes not match /%s/:\n%s\n' "$*" "$pattern" "$output"
  exit 1
fi
echo "ok: exit $code, output matches /$pattern/"

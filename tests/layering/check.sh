#!/usr/bin/env bash
# check.sh BUILD_DIR MODULE:HEADER ... (tests/layering/CMakeLists.txt): for
# each module, layering_ok_MODULE must build and layering_bad_MODULE must
# fail because HEADER is not found from hf_MODULE.
set -u
build=$1
shift
failed=0
for probe in "$@"; do
  module=${probe%%:*}
  header=${probe#*:}
  if ! out=$(cmake --build "$build" --target "layering_ok_$module" 2>&1); then
    echo "FAIL: hf_$module's own header does not build alone:"
    echo "$out"
    failed=1
  elif out=$(cmake --build "$build" --target "layering_bad_$module" 2>&1); then
    echo "FAIL: hf_$module includes $header and builds"
    failed=1
  elif ! grep -q "$header: No such file or directory" <<<"$out"; then
    echo "FAIL: hf_$module including $header failed, but not for want of the header:"
    echo "$out"
    failed=1
  else
    echo "ok: hf_$module cannot include $header"
  fi
done
exit $failed

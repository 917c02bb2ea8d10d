#!/usr/bin/env bash
# Usage: compare_outputs.sh REF_DIR NEW_DIR (two run_reference.sh outputs): byte-compares every file (text files after replacing each
# side's own directory path with DIR, since outputs record absolute paths); lists differences.
# *.stdout, calibrate.json and cal/* carry timings: compare cal/ with compare_calibration.py.
REF=$(realpath "$1"); NEW=$(realpath "$2")
cd "$REF" || exit 2
ndiff=0
while IFS= read -r f; do
  case "$f" in ./DONE|./*.stdout|./calibrate.json|./cal/*) continue ;; esac
  if [ ! -f "$NEW/$f" ]; then echo "MISSING $f"; ndiff=$((ndiff+1)); continue; fi
  if cmp -s "$f" "$NEW/$f"; then continue; fi
  if grep -qI . "$f" && cmp -s <(sed "s#$REF#DIR#g" "$f") <(sed "s#$NEW#DIR#g" "$NEW/$f"); then
    continue
  fi
  echo "DIFFERS $f"; ndiff=$((ndiff+1))
done < <(find . -type f | sort)
(cd "$NEW" && find . -type f | sort) | while IFS= read -r f; do
  [ -f "$REF/$f" ] || echo "EXTRA $f"
done
echo "$ndiff files differ"

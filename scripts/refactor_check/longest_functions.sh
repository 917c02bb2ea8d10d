#!/usr/bin/env bash
# Prints the longest functions (lines, by Universal Ctags) in src/ and apps/: longest_functions.sh [N]
cd "$(git rev-parse --show-toplevel)"
ctags -R --fields=+ne --c++-kinds=f --languages=C++ -o - src apps 2>/dev/null |
  awk -F'\t' '{ line=""; end=""; for (i=4;i<=NF;i++){ if ($i ~ /^line:/) line=substr($i,6); if ($i ~ /^end:/) end=substr($i,5);} if (line!="" && end!="") print end-line+1, $2":"line, $1 }' |
  sort -rn | head -${1:-10}

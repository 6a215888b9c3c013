#!/bin/sh
# The house rules of ARCHITECTURE.md that a script can check, one per CTest test (rules.RULE):
#   format          every C++ file as clang-format 14 lays it out (.clang-format: Google, 100 columns)
#   file-length     no source file under src/ over 600 lines
#   function-length no function in src/ or apps/ over 120 lines (as universal-ctags sees them)
#   occt-includes   OpenCASCADE headers only in the modules that use it (src/brep, src/export,
#                   src/synth) and in their tests
# Usage: house_rules.sh RULE ROOT [TOOL] (TOOL: clang-format for format, ctags for function-length).
# Each violation is named with its file (and line); the test fails when there is one.
set -eu
rule=$1
cd "$2"
tool=${3:-}
bad=0
case "$rule" in
  format)
    if ! "$tool" --version 2>/dev/null | grep -q "version 14\."; then
      echo "rules.format: '$tool' is not clang-format 14 (scripts/setup installs clang-format-14)"
      exit 1
    fi
    for f in $(find apps bench fuzz include src tests \( -name '*.cpp' -o -name '*.h' \) | sort); do
      if ! "$tool" --dry-run --Werror "$f" >/dev/null 2>&1; then
        echo "$f: not in the house layout (fix: $tool -i $f)"
        bad=1
      fi
    done
    ;;
  file-length)
    for f in $(find src \( -name '*.cpp' -o -name '*.h' \) | sort); do
      n=$(wc -l <"$f")
      if [ "$n" -gt 600 ]; then
        echo "$f: $n lines (at most 600: split it along its stages)"
        bad=1
      fi
    done
    ;;
  function-length)
    if ! "$tool" --version 2>/dev/null | grep -q "Universal Ctags"; then
      echo "rules.function-length: '$tool' is not universal-ctags (scripts/setup installs it)"
      exit 1
    fi
    long=$("$tool" --languages=C++ --kinds-C++=f --fields=+ne -f - -R src apps |
           awk -F'\t' '{ start = ""; end = ""
                         for (i = 4; i <= NF; ++i) {
                           if ($i ~ /^line:/) start = substr($i, 6)
                           if ($i ~ /^end:/) end = substr($i, 5)
                         }
                         if (end != "" && end - start + 1 > 120)
                           printf "%s:%s: %s is %d lines (at most 120)\n", $2, start, $1, end - start + 1 }')
    if [ -n "$long" ]; then
      echo "$long"
      bad=1
    fi
    ;;
  occt-includes)
    hits=$(grep -rnE '#include *[<"][A-Za-z0-9]+_?[A-Za-z0-9_]*\.hxx[>"]' apps bench fuzz include src tests |
           grep -vE '^(src|tests)/(brep|export|synth)/' || true)
    if [ -n "$hits" ]; then
      echo "$hits" | sed 's/$/  <- OpenCASCADE outside brep, export and synth/'
      bad=1
    fi
    ;;
  *)
    echo "house_rules.sh: unknown rule '$rule'"
    exit 2
    ;;
esac
exit $bad

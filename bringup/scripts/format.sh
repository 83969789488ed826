#!/usr/bin/env bash
# Formats every tracked C++ file with the repository's .clang-format (Debian's clang-format).
# usage: format.sh          rewrite the files in place
#        format.sh --check  list the files that differ from the format and exit 1 if any
set -euo pipefail
cd "$(dirname "$0")/../.."
if ! command -v clang-format > /dev/null; then
  echo "format.sh: clang-format not found (bash bringup/scripts/setup.sh installs it)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.hpp' '*.cc')
if [ "${1:-}" = "--check" ]; then
  bad=()
  for f in "${files[@]}"; do
    clang-format --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
  done
  if [ ${#bad[@]} -gt 0 ]; then
    echo "format.sh: ${#bad[@]} file(s) differ from .clang-format (run bash bringup/scripts/format.sh):"
    printf '  %s\n' "${bad[@]}"
    exit 1
  fi
  echo "format.sh: ${#files[@]} files match .clang-format ($(clang-format --version))"
  exit 0
fi
clang-format -i "${files[@]}"
echo "format.sh: formatted ${#files[@]} files"

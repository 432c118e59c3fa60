#!/usr/bin/env bash
# Checks that the documentation says what the code does:
#   scripts/check-docs.sh [BUILD_DIR]      (default BUILD_DIR: build; the tests run it)
# 1. docs/tools.md is what scripts/make-tools-doc.sh writes from the tools' --help.
# 2. Every tool command in the code blocks of README.md and docs/*.md names a subcommand and flags
#    that the tool's --help lists.
# 3. Every picture and relative link of README.md, docs/*.md and data/models/README.md exists, and
#    every repository path they name in backticks (scripts/..., docs/..., data/..., ...) exists.
# 4. Every section of docs/results.md that a comment or doc cites by its title exists.
# 5. No file carries diary numbering, people or the experiment letters the recipes were once named by
#    (their names now: scripts/make-experiment-data.sh, scripts/make-experiment-networks.sh).
# Prints one line per finding and exits 1 if there is any.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(realpath -m "${1:-build}")
tools=$build/tools
self=scripts/check-docs.sh
findings=0
finding() { echo "check-docs: $*"; findings=$((findings + 1)); }

# 1. The tools reference.
if [ -x "$tools/track" ]; then
  if ! diff -q <(bash scripts/make-tools-doc.sh "$build") docs/tools.md > /dev/null; then
    finding "docs/tools.md differs from the tools' --help: run scripts/make-tools-doc.sh $build > docs/tools.md"
  fi
else
  finding "$tools/track is missing: build the tools to check docs/tools.md and the commands"
fi

# 2. Commands in code blocks. A command is a segment of a line (split at &&, ; and |) whose first
# word is a tool's name, bare or as a path (build/tools/track, $tools/track); comments are dropped
# and continuation lines ending in a backslash join it.
tool_names=" $(ls tools | grep -v -e CMakeLists.txt -e common | tr _ - | tr '\n' ' ')"
help_dir=$(mktemp -d)
trap 'rm -rf "$help_dir"' EXIT
help_of() {  # help_of TOOL [SUBCOMMAND]: the tool's --help, cached.
  local key=$1${2:+_$2}
  [ -f "$help_dir/$key" ] || "$tools/$1" ${2:+"$2"} --help > "$help_dir/$key" 2>&1 || true
  cat "$help_dir/$key"
}
subcommands_of() { help_of "$1" | awk '/^Subcommands:/ { on = 1; next } on && NF { print $1 }'; }
check_command() {  # check_command WHERE WORDS...: the subcommand and flags against the tool's --help.
  local where=$1 tool=${2##*/} sub="" word flag
  shift 2
  if [ -n "$(subcommands_of "$tool")" ]; then
    sub=${1:-}
    if ! subcommands_of "$tool" | grep -qx -- "$sub"; then
      finding "$where: '$tool $sub' is not a subcommand of $tool"
      return
    fi
  fi
  for word in "$@"; do
    [[ $word == --?* ]] || continue
    flag=${word%%=*}
    help_of "$tool" $sub | grep -qE -- "(^|[ ,])$flag([ ,={[]|$)" ||
      finding "$where: $tool${sub:+ $sub} has no flag $flag"
  done
}
if [ -x "$tools/track" ]; then
  for doc in README.md docs/*.md; do
    [ "$doc" = docs/tools.md ] && continue
    awk '/^```/ { block = !block; next }
         block { sub(/(^|[ \t])#.*$/, "")
                 if (joined != "") { $0 = joined " " $0; n = start } else { n = FNR }
                 if (/\\$/) { sub(/\\$/, ""); joined = $0; start = n; next }
                 joined = ""; print n ": " $0 }' "$doc" > "$help_dir/lines"
    while IFS= read -r numbered; do
      line=${numbered#*: }
      line=${line//&&/;}
      line=${line//|/;}
      IFS=';' read -r -a segments <<< "$line"
      for segment in "${segments[@]}"; do
        read -r -a words <<< "$segment"
        [ ${#words[@]} -gt 0 ] || continue
        first=${words[0]}
        [[ $tool_names == *" ${first##*/} "* ]] || continue
        [[ $first == */* && $first != build/tools/* && $first != '$tools/'* ]] && continue
        check_command "$doc:${numbered%%:*}" "${words[@]}"
      done
    done < "$help_dir/lines"
  done
fi

# 3. Pictures, links and paths.
for doc in README.md docs/*.md data/models/README.md; do
  dir=$(dirname "$doc")
  grep -oE '\]\([^)#]+' "$doc" | sed 's/^](//' | while IFS= read -r target; do
    [[ $target == http* || $target == mailto:* ]] && continue
    [ -e "$dir/$target" ] || echo "check-docs: $doc links to $target, which does not exist"
  done || true
  grep -oE '`(scripts|docs|data|libhandpose|tools|tests|benchmarks|cmake)/[A-Za-z0-9_./-]+`' "$doc" | tr -d '`' |
    while IFS= read -r path; do
      [ -e "$path" ] || echo "check-docs: $doc names $path, which does not exist"
    done || true
done > "$help_dir/paths"
while IFS= read -r line; do finding "${line#check-docs: }"; done < "$help_dir/paths"

# 4. Cited sections of the results page.
{ grep -rhoE 'results\.md, "[^"]+"' --exclude="$(basename "$self")" README.md docs libhandpose tools tests scripts benchmarks data/models/README.md |
  sed -E 's/^results\.md, "([^"]+)"$/\1/' | sort -u | while IFS= read -r title; do
    grep -qxE "#+ $title" docs/results.md || echo "docs/results.md has no section \"$title\", which is cited"
  done; } > "$help_dir/titles" || true
while IFS= read -r line; do finding "$line"; done < "$help_dir/titles"

# 5. Diary numbering, people and experiment letters.
scan=(README.md docs libhandpose tools tests scripts benchmarks data/models/README.md)
{
  grep -rnIiE 'sessions? [0-9]|engin[e]er' "${scan[@]}" --exclude="$(basename "$self")" || true
  grep -rnIE '\b(tsN|ts13|cNv|fbN|ftN|ftD|fND|Jx|cN[a-z][0-9]?|cD[a-z][0-9]?|pN[a-z][0-9]?)\b|\bnetworks? [A-Z]\b' \
    "${scan[@]}" --exclude="$(basename "$self")" || true
} > "$help_dir/words"
while IFS= read -r line; do finding "diary word or experiment letter: $line"; done < "$help_dir/words"

if [ "$findings" -gt 0 ]; then
  echo "check-docs: $findings finding(s)"
  exit 1
fi
echo "check-docs: README.md, docs/ and the comments agree with the code"
